"""The Python module against the library's contracts: scenes from files and dicts, planning with
certified paths (tightfit.validate and the independent oracle), numpy shapes, exceptions with the
CLI's messages, the GIL released while planning, determinism."""

import json
import pickle
import subprocess
import threading
import time

import numpy as np
import pytest

import tightfit
from conftest import oracle_verdict


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def cli_error_line(cli, scene_file, tmp_path):
    """The one line `tightfit plan` prints for a bad scene file, without its "tightfit: error: "."""
    run = subprocess.run([str(cli), "plan", str(scene_file), "-o", str(tmp_path / "cli_out.json")],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2, run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("tightfit: error: "), run.stderr
    return lines[0][len("tightfit: error: "):]


def test_load_scene_from_file(scenes_dir):
    scene = tightfit.load_scene(str(scenes_dir / "wrench.json"))
    data = read_json(scenes_dir / "wrench.json")
    assert scene.name == "wrench"
    assert scene.robot.shape == (len(data["robot"]), 2) and scene.robot.dtype == np.float64
    assert len(scene.obstacles) == len(data["obstacles"])
    assert all(o.ndim == 2 and o.shape[1] == 2 for o in scene.obstacles)
    assert scene.start.shape == (3,) and scene.start.dtype == np.float64
    np.testing.assert_array_equal(scene.start, np.array(data["start"], dtype=np.float64))
    np.testing.assert_array_equal(scene.goal, np.array(data["goal"], dtype=np.float64))
    assert scene.settings == data.get("tightfit", {})


def test_scene_from_dict_equals_the_file(scenes_dir):
    from_file = tightfit.load_scene(str(scenes_dir / "fish.json"))
    from_dict = tightfit.scene_from_dict(read_json(scenes_dir / "fish.json"))
    assert from_dict.to_dict() == from_file.to_dict()
    # to_dict reads back to the same scene, and a Scene pickles as its JSON.
    assert tightfit.scene_from_dict(from_file.to_dict()).to_dict() == from_file.to_dict()
    assert pickle.loads(pickle.dumps(from_file)).to_dict() == from_file.to_dict()
    # numpy arrays in the dict (the Scene's own properties) are lists to it.
    arrays = {"robot": from_file.robot, "obstacles": from_file.obstacles, "boundary": from_file.boundary,
              "start": from_file.start, "goal": from_file.goal, "name": "fish", "tightfit": from_file.settings}
    assert tightfit.scene_from_dict(arrays).to_dict() == from_file.to_dict()
    text = (scenes_dir / "fish.json").read_text(encoding="utf-8")
    assert tightfit.scene_from_json(text).to_dict() == from_file.to_dict()


@pytest.mark.parametrize("name", ["wrench", "fish", "keyhole_0.5"])
def test_plan_corpus_scene_certified_twice(name, scenes_dir, tmp_path):
    scene_file = scenes_dir / f"{name}.json"
    scene = tightfit.load_scene(str(scene_file))
    result = tightfit.plan(scene, time_limit=60)
    assert result.status == "solved", result.reason
    assert result.solved
    assert result.path.dtype == np.float64 and result.path.ndim == 2 and result.path.shape[1] == 3
    assert result.path.shape[0] >= 2
    np.testing.assert_array_equal(result.path[0], scene.start)
    np.testing.assert_array_equal(result.path[-1], scene.goal)
    assert isinstance(result.stats, dict)
    assert result.stats["steps"] == result.path.shape[0] - 1
    assert result.stats["opened_nodes"] > 0
    verdict = tightfit.validate(scene, result.path)
    assert verdict["valid"] is True and verdict["collisions"] == 0, verdict
    assert tightfit.validate(scene, result)["valid"] is True
    path_file = tmp_path / "path.json"
    path_file.write_text(json.dumps(result.to_dict()), encoding="utf-8")
    code, oracle = oracle_verdict(scene_file, path_file)
    assert code == 0 and oracle["valid"] is True, oracle


def test_plan_accepts_a_path_and_a_dict(scenes_dir):
    by_path = tightfit.plan(scenes_dir / "wrench.json")
    by_str = tightfit.plan(str(scenes_dir / "wrench.json"))
    by_dict = tightfit.plan(read_json(scenes_dir / "wrench.json"))
    assert by_path.same_outcome(by_str) and by_path.same_outcome(by_dict)
    assert by_path.status == "solved"


def test_not_solved_outcomes_are_values(scenes_dir):
    infeasible = tightfit.plan(scenes_dir / "infeasible.json", time_limit=60)
    assert infeasible.status == "no_path"
    assert infeasible.path.shape == (0, 3) and infeasible.path.dtype == np.float64
    limited = tightfit.plan(scenes_dir / "fish.json", max_nodes=1)
    assert limited.status == "limit" and limited.path.shape == (0, 3)
    assert limited.reason


def test_a_colliding_path_is_invalid_for_both_checkers(scenes_dir, tmp_path):
    scene = tightfit.load_scene(str(scenes_dir / "fish.json"))
    straight = np.stack([scene.start, scene.goal])  # through the maze's walls
    verdict = tightfit.validate(scene, straight)
    assert verdict["valid"] is False and verdict["collisions"] >= 1
    path_file = tmp_path / "straight.json"
    path_file.write_text(json.dumps({"status": "solved", "path": straight.tolist()}), encoding="utf-8")
    code, oracle = oracle_verdict(scenes_dir / "fish.json", path_file)
    assert code == 1 and oracle["valid"] is False
    assert tightfit.validate(scene, [])["valid"] is False


def test_missing_file_raises_scene_error_with_the_cli_message(cli, tmp_path):
    missing = tmp_path / "no_such_scene.json"
    with pytest.raises(tightfit.SceneError) as err:
        tightfit.load_scene(str(missing))
    assert isinstance(err.value, ValueError)
    assert str(err.value) == cli_error_line(cli, missing, tmp_path)
    assert str(missing) in str(err.value)
    with pytest.raises(tightfit.SceneError):
        tightfit.plan(missing)


@pytest.mark.parametrize("breakage, field", [
    (lambda d: d.pop("start"), 'missing key "start"'),
    (lambda d: d["robot"].__setitem__(1, [float("nan"), 0.0]), "scene.robot[1]"),
    (lambda d: d.__setitem__("robot", [[0, 0], [1, 0]]), "scene.robot"),
    (lambda d: d["obstacles"][0].__setitem__(0, "corner"), "scene.obstacles[0][0]"),
    (lambda d: d.__setitem__("tightfit", {"no_such_setting": 1}), "no_such_setting"),
])
def test_malformed_scene_dict_raises_the_cli_message(breakage, field, scenes_dir, cli, tmp_path):
    data = read_json(scenes_dir / "wrench.json")
    breakage(data)
    with pytest.raises(tightfit.SceneError) as from_dict:
        tightfit.plan(data)
    message = str(from_dict.value)
    assert field in message and "\n" not in message
    # The same scene as a file: the CLI's line exactly, which is the file's name and the dict's
    # message (NaN is not JSON: that file's message names the parse error's offset in the file).
    scene_file = tmp_path / "broken.json"
    text = json.dumps(data)
    scene_file.write_text(text, encoding="utf-8")
    with pytest.raises(tightfit.SceneError) as from_file:
        tightfit.load_scene(str(scene_file))
    cli_line = cli_error_line(cli, scene_file, tmp_path)
    assert str(from_file.value) == cli_line
    if "NaN" not in text:
        assert cli_line == f"{scene_file}: {message}"


def test_bad_arguments(scenes_dir):
    with pytest.raises(TypeError):
        tightfit.plan(42)
    with pytest.raises(tightfit.SceneError, match="heuristic_weight"):
        tightfit.plan(scenes_dir / "wrench.json", heuristic_weight=0.5)
    with pytest.raises(tightfit.SceneError, match=r"outside \[0.002, 0.5\]"):
        tightfit.plan(scenes_dir / "wrench.json", alpha_max=1.0)
    with pytest.raises(tightfit.SceneError, match="time_limit"):
        tightfit.plan(scenes_dir / "wrench.json", time_limit=float("nan"))
    with pytest.raises(tightfit.SceneError, match="shape"):
        tightfit.validate(scenes_dir / "wrench.json", np.zeros((4, 2)))
    with pytest.raises(tightfit.SceneError, match="scene: not a JSON object"):
        tightfit.scene_from_dict([1, 2, 3])


def test_gil_is_released_while_planning(scenes_dir):
    """A Python thread keeps counting while plan() runs in the main thread.  Holding the GIL through
    the plan would stop the counter between the two reads (at most a switch or two around the call);
    the infeasible scene's search takes hundreds of milliseconds, during which a thread that sleeps a
    millisecond per count counts many times.  Progress is asserted, not speed."""
    scene = tightfit.load_scene(str(scenes_dir / "infeasible.json"))
    counter = [0]
    done = threading.Event()

    def count():
        while not done.is_set():
            counter[0] += 1
            time.sleep(0.001)

    thread = threading.Thread(target=count)
    thread.start()
    try:
        before = counter[0]
        result = tightfit.plan(scene, time_limit=60)
        during = counter[0] - before
    finally:
        done.set()
        thread.join()
    assert result.status == "no_path"
    assert result.stats["opened_nodes"] > 1000  # a search long enough to count during
    assert during >= 10, f"the counter advanced {during} times while plan() ran"


def test_threads_plan_concurrently_with_the_serial_results(scenes_dir):
    names = ["wrench", "fish", "maze", "rail"]
    serial = {n: tightfit.plan(scenes_dir / f"{n}.json") for n in names}
    threaded = {}

    def run(name):
        threaded[name] = tightfit.plan(scenes_dir / f"{name}.json")

    threads = [threading.Thread(target=run, args=(n,)) for n in names]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for n in names:
        assert threaded[n].status == "solved"
        assert threaded[n].same_outcome(serial[n]), n


def test_determinism(scenes_dir):
    first = tightfit.plan(scenes_dir / "feeder.json")
    second = tightfit.plan(scenes_dir / "feeder.json")
    assert first.status == "solved"
    np.testing.assert_array_equal(first.path, second.path)
    for key in ("opened_nodes", "closed_nodes", "steps", "cells", "lps"):
        assert first.stats[key] == second.stats[key], key


def test_environment_queries(scenes_dir):
    scene = tightfit.load_scene(str(scenes_dir / "wrench.json"))
    env = tightfit.Environment(scene)
    first = env.plan()
    again = env.plan(time_limit=30)
    assert first.status == "solved" and first.same_outcome(again)
    assert first.same_outcome(tightfit.plan(scene))
    # The reverse query: start and goal swapped, certified against the scene with them swapped.
    back = env.plan(start=scene.goal, goal=scene.start)
    assert back.status == "solved", back.reason
    np.testing.assert_array_equal(back.path[0], scene.goal)
    np.testing.assert_array_equal(back.path[-1], scene.start)
    swapped = scene.to_dict()
    swapped["start"], swapped["goal"] = swapped["goal"], swapped["start"]
    assert tightfit.validate(swapped, back.path)["valid"] is True
    with pytest.raises(tightfit.SceneError, match="start"):
        env.plan(start=(1.0, 2.0))
    with pytest.raises(tightfit.SceneError, match="goal"):
        env.plan(goal=(float("inf"), 0.0, 0.0))


def test_environment_queries_from_threads_equal_serial(scenes_dir):
    # One Environment, its cover shared: queries from two Python threads at once give what they give
    # one after another (the C++ Environment is thread-safe; the GIL is released while planning).
    import threading
    scene = tightfit.load_scene(str(scenes_dir / "bend_2.json"))
    env = tightfit.Environment(scene)
    queries = [(None, None), (scene.goal, scene.start)]
    serial = [env.plan(start=s, goal=g, time_limit=60) for s, g in queries]
    results = [None, None]

    def run(k):
        results[k] = env.plan(start=queries[k][0], goal=queries[k][1], time_limit=60)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(serial, results):
        assert a.status == "solved" and a.same_outcome(b)


def test_render_svg(scenes_dir):
    scene = tightfit.load_scene(str(scenes_dir / "wrench.json"))
    result = tightfit.plan(scene)
    svg = tightfit.render_svg(scene, result.path, title="wrench: solved")
    assert isinstance(svg, str) and "<svg" in svg and svg.rstrip().endswith("</svg>")
    assert "wrench: solved" in svg
    with_cover = tightfit.render_svg(scene, None, show_cover=True)
    assert "<svg" in with_cover and len(with_cover) > len(tightfit.render_svg(scene))
