#!/usr/bin/python3
"""ompl_compare --ompl-log writes OMPL's benchmark log format: OMPL's own reader
(ompl_benchmark_statistics, Debian's ompl-demos) turns it into Planner Arena's SQLite database, in which
every planner, tightfit included, has all its runs with time, solved and path length.

    ompl_log_test.py OMPL_COMPARE OMPL_BENCHMARK_STATISTICS

With TIGHTFIT_OMPLAPP_DIR set, an OMPL.app problem is planned as well, and its planners under the
certified motion validator (geometric_NAME_certified) must be in the database too."""
import os
import sqlite3
import subprocess
import sys
import tempfile

PLANNERS = ["tightfit", "RRTConnect", "KPIECE1", "PRM", "EST", "LBKPIECE1"]
SEEDS = 2


def check_experiment(db, experiment, planners):
    cur = db.cursor()
    cur.execute("SELECT id FROM experiments WHERE name = ?", (experiment,))
    rows = cur.fetchall()
    assert len(rows) == 1, f"experiment {experiment}: {len(rows)} rows"
    exp_id = rows[0][0]
    for name, runs in planners.items():
        cur.execute(
            "SELECT r.time, r.solved, r.length, r.status FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id "
            "WHERE r.experimentid = ? AND p.name = ?", (exp_id, name))
        got = cur.fetchall()
        assert len(got) == runs, f"{experiment} {name}: {len(got)} runs, expected {runs}"
        for time, solved, length, status in got:
            assert time is not None and float(time) > 0, f"{experiment} {name}: time {time}"
            assert solved in (0, 1, "0", "1"), f"{experiment} {name}: solved {solved}"
            if int(solved):
                assert length is not None and float(length) > 0, f"{experiment} {name}: solved, length {length}"
                assert int(status) == 6, f"{experiment} {name}: solved with status {status}"  # EXACT_SOLUTION
    cur.execute("SELECT solved FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id "
                "WHERE r.experimentid = ? AND p.name = 'geometric_tightfit'", (exp_id,))
    assert int(cur.fetchone()[0]) == 1, f"{experiment}: tightfit did not solve"


def main():
    compare, statistics = sys.argv[1], sys.argv[2]
    cases = [("peg_slot_10", False)]
    omplapp = os.environ.get("TIGHTFIT_OMPLAPP_DIR", "")
    if omplapp:
        cases.append(("Maze_planar", True))
    else:
        print("TIGHTFIT_OMPLAPP_DIR is not set: the OMPL.app case (certified motion validator) is not run")
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "runs.log")
        args = [compare, "--seeds", str(SEEDS), "--time-limit", "1", "--ompl-log", log]
        if omplapp:
            args += ["--omplapp", omplapp]
        args += [name for name, _ in cases]
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
        logs = [os.path.join(tmp, f"runs.{name}.log") for name, _ in cases] if len(cases) > 1 else [log]
        for f in logs:
            assert os.path.exists(f), f"{f} not written"
        db_file = os.path.join(tmp, "runs.db")
        subprocess.run([statistics, "-d", db_file] + logs, check=True, stdout=subprocess.DEVNULL, cwd=tmp)
        db = sqlite3.connect(db_file)
        for name, is_omplapp in cases:
            planners = {"geometric_" + p: (1 if p == "tightfit" else SEEDS) for p in PLANNERS}
            if is_omplapp:
                planners.update({"geometric_" + p + "_certified": SEEDS for p in PLANNERS[1:]})
            check_experiment(db, name, planners)
            print(f"{name}: {len(planners)} planners with their runs in the database")


if __name__ == "__main__":
    main()
