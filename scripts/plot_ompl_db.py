#!/usr/bin/python3
"""Plots Planner Arena's database (made by OMPL's ompl_benchmark_statistics from the logs that
`ompl_compare --ompl-log` writes): per scene and planner, the median time (an unsolved run counts as the
time limit) and the fraction of runs whose path tightfit::validate_path certifies.

    scripts/plot_ompl_db.py DB OUT.png

Needs Debian's python3-matplotlib (scripts/install-deps.sh)."""
import sqlite3
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    db_file, out = sys.argv[1], sys.argv[2]
    db = sqlite3.connect(db_file)
    cur = db.cursor()
    cur.execute("SELECT id, name, timelimit FROM experiments ORDER BY id")
    experiments = cur.fetchall()
    cur.execute("SELECT DISTINCT name FROM plannerConfigs ORDER BY id")
    planners = [p[0] for p in cur.fetchall()]
    times = {p: [] for p in planners}
    certified = {p: [] for p in planners}
    for exp_id, _, limit in experiments:
        for p in planners:
            cur.execute("SELECT r.time, r.solved, r.certified FROM runs r JOIN plannerConfigs c ON r.plannerid = c.id "
                        "WHERE r.experimentid = ? AND c.name = ?", (exp_id, p))
            runs = cur.fetchall()
            if not runs:
                times[p].append(float("nan"))
                certified[p].append(float("nan"))
                continue
            t = [float(time) if int(solved) else float(limit) for time, solved, _ in runs]
            times[p].append(statistics.median(t))
            certified[p].append(sum(int(c or 0) for _, _, c in runs) / len(runs))
    names = [e[1] for e in experiments]
    x = range(len(names))
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(max(8, 0.45 * len(names)), 8), sharex=True)
    markers = "os^vD<>phX*P"
    for k, p in enumerate(planners):
        label = p.replace("geometric_", "")
        style = dict(marker=markers[k % len(markers)], linestyle="none", label=label, alpha=0.8)
        if label == "tightfit":
            style.update(color="black", markersize=8)
        top.plot(x, times[p], **style)
        bottom.plot(x, certified[p], **style)
    top.set_yscale("log")
    top.set_ylabel("median time, s (unsolved = limit)")
    bottom.set_ylabel("runs certified (fraction)")
    bottom.set_ylim(-0.05, 1.05)
    bottom.set_xticks(list(x))
    bottom.set_xticklabels(names, rotation=70, ha="right", fontsize=8)
    top.legend(fontsize=7, ncol=4, loc="upper left")
    top.set_title("tightfit and OMPL 1.5 planners (Planner Arena database from ompl_compare --ompl-log)")
    top.grid(True, which="both", alpha=0.3)
    bottom.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    main()
