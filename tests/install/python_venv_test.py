#!/usr/bin/env python3
"""The README's install, done as a user does it: a venv made by the README's command, the README's
pip command, then the module's pytest files run with that venv's interpreter from a folder outside
the source tree (test_installed.py checks the package comes from the venv and runs fig7 to
`reached`), and `pip wheel` of the same tree.

    python_venv_test.py SOURCE_DIR BUILD_DIR WORK_DIR [DMIASIM_BINARY]

The build is BUILD_DIR's (DMIASIM_BUILD_DIR), already made by the CTest run. Prints `skipped: ...`
(CTest's skip pattern) when this interpreter cannot make a venv with pip in it (python3-venv
missing); any other failure fails.
"""
import os
import pathlib
import shutil
import subprocess
import sys
import zipfile


def run(cmd, **kw):
    print("+", " ".join(str(c) for c in cmd), flush=True)
    subprocess.run([str(c) for c in cmd], check=True, **kw)


def main():
    src, build, work = (pathlib.Path(a).resolve() for a in sys.argv[1:4])
    binary = sys.argv[4] if len(sys.argv) > 4 else ""
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    venv = work / "venv"
    # README: /usr/bin/python3 -m venv --system-site-packages .venv (here: the build's interpreter)
    made = subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)],
                          capture_output=True, text=True)
    py = venv / "bin" / "python"
    if made.returncode != 0 or subprocess.run([py, "-m", "pip", "--version"], capture_output=True).returncode != 0:
        print(f"skipped: {sys.executable} cannot make a venv with pip ({made.stderr.strip() or 'no pip in it'}); "
              "Debian: apt-get install python3-venv")
        return
    env = dict(os.environ, DMIASIM_BUILD_DIR=str(build), PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1")
    env.pop("PYTHONPATH", None)  # only what the venv holds
    # README: .venv/bin/python -m pip install --no-build-isolation .
    run([py, "-m", "pip", "install", "--no-build-isolation", "--no-cache-dir", "."], cwd=src, env=env)
    outside = work / "elsewhere"
    outside.mkdir()
    test_env = dict(env, DMIASIM_SOURCE_DIR=str(src), DMIASIM_EXPECT_INSTALLED=str(venv), PYTHONDONTWRITEBYTECODE="1")
    if binary:
        test_env["DMIASIM_BINARY"] = binary
    run([py, "-c", "import dmiasim, sys; print(dmiasim.__file__); "
         "s = dmiasim.Simulation(dmiasim.scenario_path('paper/fig7-crawler.yaml')); o = s.run()['outcome']; "
         "print(o); sys.exit(o != 'reached')"], cwd=outside, env=test_env)
    run([py, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rs", src / "tests" / "python"], cwd=outside, env=test_env)
    # README: .venv/bin/python -m pip wheel --no-build-isolation --no-deps . -w dist
    wheels = work / "wheels"
    run([py, "-m", "pip", "wheel", "--no-build-isolation", "--no-deps", "--no-cache-dir", ".", "-w", wheels],
        cwd=src, env=env)
    (wheel,) = wheels.glob("dmiasim-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for need in ("dmiasim/__init__.py", "dmiasim/_dmiasim.pyi", "dmiasim/__init__.pyi", "dmiasim/py.typed",
                 "dmiasim/scenarios/paper/fig7-crawler.yaml", "dmiasim/scenarios/maps/office.yaml"):
        if need not in names:
            sys.exit(f"{wheel.name} lacks {need}")
    if not any(n.startswith("dmiasim/_dmiasim") and n.endswith(".so") for n in names):
        sys.exit(f"{wheel.name} has no extension module")
    print(f"{wheel.name}: {len(names)} files")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
