#!/usr/bin/python3
"""Plans one scene with the Python module and writes the path file and a picture.

    PYTHONPATH=build/python /usr/bin/python3 examples/plan_scene.py examples/scenes/wrench.json \
        -o wrench_path.json --svg wrench.svg

Prints one line: status, poses, certified validity, time.  Exit 0 when solved and valid, 1 for any
other outcome, 2 for bad input (the message is the CLI's).
"""

import argparse
import json
import sys

import tightfit


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", help="scene file (JSON)")
    parser.add_argument("-o", "--output", help="path file to write (JSON)")
    parser.add_argument("--svg", help="picture to write (SVG)")
    parser.add_argument("--time-limit", type=float, default=60.0, help="seconds (default 60)")
    args = parser.parse_args()
    try:
        scene = tightfit.load_scene(args.scene)
    except tightfit.SceneError as e:
        print(f"plan_scene: error: {e}", file=sys.stderr)
        return 2
    result = tightfit.plan(scene, time_limit=args.time_limit)
    verdict = tightfit.validate(scene, result.path) if result.solved else {"valid": False}
    if args.output:
        with open(args.output, "w", encoding="utf-8") as f:
            json.dump(result.to_dict(), f, indent=2)
            f.write("\n")
    if args.svg:
        with open(args.svg, "w", encoding="utf-8") as f:
            f.write(tightfit.render_svg(scene, result.path, title=f"{scene.name}: {result.status}"))
    print(f"{scene.name}: {result.status}  poses {result.path.shape[0]}  valid {verdict['valid']}  "
          f"time {result.stats['time_s']:.3f} s")
    return 0 if result.solved and verdict["valid"] else 1


if __name__ == "__main__":
    sys.exit(main())
