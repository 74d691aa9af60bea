"""tightfit: fine motion planning of a rigid planar robot (x, y, theta) through tight polygonal scenes.

    import tightfit
    scene = tightfit.load_scene("examples/scenes/wrench.json")   # or tightfit.scene_from_dict({...})
    result = tightfit.plan(scene, time_limit=10)
    result.status, result.path.shape, result.stats["opened_nodes"]  # 'solved', (N, 3), ...
    tightfit.validate(scene, result.path)["valid"]                  # certified for the whole robot

Errors are exceptions carrying the CLI's one-line messages: SceneError (a ValueError) for bad input,
InternalError (a RuntimeError) for a bug in tightfit, OutputError (an OSError) for a file that cannot
be written.  Planning, validating and rendering release the GIL, so threads plan concurrently.
`batch(client, scenes)` plans many scenes as tasks on a Dask cluster (docs/python.md).
"""

from __future__ import annotations

import dataclasses
import json
import os
from typing import Any, Optional, Union

import numpy as np

from ._tightfit import InternalError, OutputError, Scene, SceneError, load_scene, render_svg
from ._tightfit import scene_from_json
from ._tightfit import _Environment, _plan
from ._tightfit import validate as _validate

__all__ = [
    "Environment", "InternalError", "OutputError", "PlanResult", "Scene", "SceneError", "as_scene", "batch",
    "load_scene", "plan", "render_svg", "scene_from_dict", "scene_from_json", "validate",
]

SceneLike = Union[Scene, dict, str, os.PathLike]


@dataclasses.dataclass(frozen=True, eq=False)
class PlanResult:
    """One planning outcome, as in the path file.

    status: "solved", "no_path", "limit", "invalid_start" or "invalid_goal" (the path file's strings);
    reason: a human-readable detail; path: an N x 3 float64 array of poses (x, y, theta), from the
    start to the goal when solved, (0, 3) otherwise; stats: the path file's "stats" dict.
    """

    status: str
    reason: str
    path: np.ndarray
    stats: dict

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    def to_dict(self) -> dict:
        """The path file's content (`tightfit validate SCENE FILE` reads json.dumps of it)."""
        return {"status": self.status, "reason": self.reason, "path": self.path.tolist(), "stats": self.stats}

    def same_outcome(self, other: "PlanResult") -> bool:
        """Same status and bit-identical path (the statistics' times aside): determinism checks."""
        return self.status == other.status and self.path.shape == other.path.shape and bool(
            np.array_equal(self.path, other.path))


def _result(raw: tuple) -> PlanResult:
    status, reason, path, stats = raw
    return PlanResult(status=status, reason=reason, path=path, stats=stats)


def _plain(value: Any) -> Any:
    """numpy arrays and scalars (Scene.robot, Scene.start, ...) as the lists and numbers JSON has."""
    if isinstance(value, (np.ndarray, np.generic)):
        return value.tolist()
    raise TypeError(f"scene: a {type(value).__name__} is not a JSON value")


def scene_from_dict(scene: dict) -> Scene:
    """A Scene from a dict in the scene-file format (numpy arrays allowed for the lists), checked as
    a scene file is: it is serialized with json.dumps and parsed with every check a file gets, so a
    SceneError names the field at fault ("scene.robot[2]: ...") and NaN, which is not JSON, is refused."""
    if not isinstance(scene, dict):
        raise SceneError("scene: not a JSON object (a dict)")
    return scene_from_json(json.dumps(scene, default=_plain))


def as_scene(scene: SceneLike) -> Scene:
    """A Scene from a Scene, a dict in the scene-file format, or a scene file's path."""
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, dict):
        return scene_from_dict(scene)
    if isinstance(scene, (str, os.PathLike)):
        return load_scene(os.fspath(scene))
    raise TypeError(f"scene: expected a tightfit.Scene, a dict or a file path, not {type(scene).__name__}")


def plan(scene: SceneLike, time_limit: Optional[float] = None, **settings: Any) -> PlanResult:
    """Plans scene.start -> scene.goal.

    time_limit: seconds of wall clock for the whole solve (cover, search, certification); None keeps
    the scene's "tightfit" setting or the default 60 s, <= 0 means none.  settings: max_nodes,
    robot_points, alpha_max, step, heuristic_weight, max_memory_mb, certify (as the CLI's flags; None
    keeps the scene's own).  A planning outcome is never an exception; bad input raises SceneError.
    """
    return _result(_plan(as_scene(scene), time_limit=time_limit, **settings))


def validate(scene: SceneLike, path: Union[np.ndarray, PlanResult, list], tol: float = 0.0) -> dict:
    """Certified check of a path for the whole robot polygon, continuously along every segment: the
    verdict dict `tightfit validate` prints ("valid", "segments", "collisions", "reason", ...)."""
    if isinstance(path, PlanResult):
        path = path.path
    path = np.asarray(path, dtype=np.float64)
    return _validate(as_scene(scene), path.reshape(0, 3) if path.size == 0 else path, tol)


class Environment:
    """A scene's geometry and settings with the free-space cover built once; queries planned against it.

    env = tightfit.Environment(scene, heuristic_weight=4)
    env.plan()                                   # scene.start -> scene.goal, on the cover built once
    env.plan(start=(x, y, theta), goal=None)     # another query, on the same cover
    Queries on one Environment may run concurrently from several threads (tightfit::Environment).
    """

    def __init__(self, scene: SceneLike, **settings: Any) -> None:
        self._env = _Environment(as_scene(scene), **settings)

    @property
    def scene(self) -> Scene:
        return self._env.scene

    def plan(self, start=None, goal=None, time_limit: Optional[float] = None) -> PlanResult:
        return _result(self._env.plan(start=start, goal=goal, time_limit=time_limit))


from ._batch import batch  # noqa: E402  (uses plan, defined above)

# The exceptions and the scene read as tightfit.X in messages and reprs, not tightfit._tightfit.X.
for _cls in (InternalError, OutputError, Scene, SceneError):
    _cls.__module__ = "tightfit"
del _cls
