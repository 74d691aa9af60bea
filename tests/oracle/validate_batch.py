#!/usr/bin/python3
"""Runs validate_path.py on many (scene, path) pairs in one process (numpy and shapely are imported
once, which is most of a single call's 0.3 s).

Usage:
    /usr/bin/python3 validate_batch.py SCENE1.json PATH1.json [SCENE2.json PATH2.json ...]

Prints one line per pair: the exit code validate_path.py would give (0 valid, 1 invalid, 2 bad
input), a tab, and its one-line JSON summary.  Exits 0 when every pair is valid, 1 otherwise.
"""
import contextlib
import io
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import validate_path  # noqa: E402


def main(argv):
    if len(argv) == 0 or len(argv) % 2 != 0:
        print(__doc__, file=sys.stderr)
        return 2
    worst = 0
    for i in range(0, len(argv), 2):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            rc = validate_path.main([argv[i], argv[i + 1]])
        print("%d\t%s" % (rc, out.getvalue().strip()), flush=True)
        worst = max(worst, 1 if rc != 0 else 0)
    return worst


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
