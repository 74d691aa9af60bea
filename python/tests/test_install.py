"""`cmake --install` puts the package where python3 finds it once the prefix's
lib/python3/dist-packages is on PYTHONPATH (TIGHTFIT_PYTHON_INSTALL_DIR)."""

import os
import subprocess

from conftest import BINARY_DIR, SCENES_DIR


def test_installed_package_imports_and_plans(tmp_path):
    prefix = tmp_path / "prefix"
    install = subprocess.run(["cmake", "--install", str(BINARY_DIR), "--prefix", str(prefix), "--component", "python"],
                             capture_output=True, text=True, timeout=300)
    assert install.returncode == 0, install.stdout + install.stderr
    site = prefix / "lib" / "python3" / "dist-packages"
    assert (site / "tightfit" / "__init__.py").is_file()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    code = ("import tightfit, sys; r = tightfit.plan(sys.argv[1]); "
            "print(tightfit.__file__); print(r.status, r.path.shape)")
    run = subprocess.run(["/usr/bin/python3", "-c", code, str(SCENES_DIR / "wrench.json")], capture_output=True,
                         text=True, env=env, cwd=tmp_path, timeout=300)
    assert run.returncode == 0, run.stderr
    module_file, outcome = run.stdout.strip().splitlines()
    assert module_file.startswith(str(site))
    assert outcome.startswith("solved (")
