"""examples/plan_scene.py runs as documented: a solved scene's path file is certified by the oracle."""

import json
import subprocess

from conftest import SOURCE_DIR, oracle_verdict, pythonpath_env

EXAMPLE = SOURCE_DIR / "examples" / "plan_scene.py"


def run_example(*args):
    return subprocess.run(["/usr/bin/python3", str(EXAMPLE), *map(str, args)], capture_output=True, text=True,
                          env=pythonpath_env(), timeout=300)


def test_example_plans_writes_and_certifies(scenes_dir, tmp_path):
    out, svg = tmp_path / "wrench_path.json", tmp_path / "wrench.svg"
    run = run_example(scenes_dir / "wrench.json", "-o", out, "--svg", svg)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("wrench: solved  poses ") and "valid True" in run.stdout
    assert json.loads(out.read_text(encoding="utf-8"))["status"] == "solved"
    assert "<svg" in svg.read_text(encoding="utf-8")
    code, verdict = oracle_verdict(scenes_dir / "wrench.json", out)
    assert code == 0 and verdict["valid"] is True, verdict


def test_example_bad_input_and_no_path(scenes_dir, tmp_path):
    missing = run_example(tmp_path / "missing.json")
    assert missing.returncode == 2
    assert missing.stderr.strip() == f"plan_scene: error: {tmp_path / 'missing.json'}: cannot read: No such file or directory"
    infeasible = run_example(scenes_dir / "infeasible.json")
    assert infeasible.returncode == 1 and "infeasible: no_path" in infeasible.stdout
