"""Builds the Python package dmiasim with CMake (pyproject.toml names this as its build).

`pip install --no-build-isolation .` and `pip wheel --no-build-isolation .` run it. The extension
dmiasim._dmiasim is the CMake target dmiasim_python, built in

- $DMIASIM_BUILD_DIR when set (an existing, configured build tree), else
- build/release (tools/demo and `cmake --preset release` make it) when that tree was configured
  for a Python with the same extension suffix as the one running pip, else
- build/python-<suffix>, configured here for the running interpreter (Release, no tests).

Only the module and the libraries it links are built. The package ships the pure-Python part,
the type stubs, py.typed and the scenarios (dmiasim.scenarios_dir()).
"""
import importlib.util
import os
import pathlib
import re
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

ROOT = pathlib.Path(__file__).resolve().parent


def version():
    m = re.search(r"project\(dmiasim VERSION ([0-9.]+)", (ROOT / "CMakeLists.txt").read_text())
    if not m:
        sys.exit("setup.py: no `project(dmiasim VERSION ...)` in CMakeLists.txt")
    return m.group(1)


def fail(message):
    sys.exit("dmiasim setup.py: " + message)


def cache_value(build_dir, key):
    cache = build_dir / "CMakeCache.txt"
    if not cache.is_file():
        return None
    m = re.search(r"^" + re.escape(key) + r":[A-Z]+=(.*)$", cache.read_text(), re.M)
    return m.group(1) if m else None


def suffix_of(python):
    out = subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX'))"],
                         capture_output=True, text=True)
    return out.stdout.strip() if out.returncode == 0 else None


def choose_build_dir():
    """(build dir, whether it must be configured first)."""
    own_suffix = sysconfig.get_config_var("EXT_SUFFIX")
    given = os.environ.get("DMIASIM_BUILD_DIR")
    if given:
        d = pathlib.Path(given).resolve()
        if not (d / "CMakeCache.txt").is_file():
            fail(f"DMIASIM_BUILD_DIR={given} is not a configured CMake build tree (no CMakeCache.txt)")
        return d, False
    release = ROOT / "build" / "release"
    py = cache_value(release, "Python_EXECUTABLE")
    if py and cache_value(release, "DMIASIM_PYTHON") == "ON" and suffix_of(py) == own_suffix:
        return release, False
    tag = own_suffix.strip(".").replace(".so", "") or "python"
    d = ROOT / "build" / ("python-" + tag)
    return d, not (d / "CMakeCache.txt").is_file()


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        cmake = shutil.which("cmake") or fail("cmake is not on PATH (tools/setup installs it)")
        build_dir, configure = choose_build_dir()
        env = dict(os.environ)
        env.setdefault("CMAKE_CXX_COMPILER_LAUNCHER", "ccache" if shutil.which("ccache") else "")
        env.setdefault("CMAKE_C_COMPILER_LAUNCHER", env["CMAKE_CXX_COMPILER_LAUNCHER"])
        if not env["CMAKE_CXX_COMPILER_LAUNCHER"]:
            del env["CMAKE_CXX_COMPILER_LAUNCHER"], env["CMAKE_C_COMPILER_LAUNCHER"]
        if configure:
            gen = ["-G", "Ninja"] if shutil.which("ninja") else []
            self.spawn([cmake, "-S", str(ROOT), "-B", str(build_dir), *gen, "-DCMAKE_BUILD_TYPE=Release",
                        f"-DPython_EXECUTABLE={sys.executable}", "-DDMIASIM_PYTHON=ON",
                        "-DDMIASIM_BUILD_TESTS=OFF", "-DDMIASIM_BUILD_BENCHMARKS=OFF"])
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 2))
        subprocess.run([cmake, "--build", str(build_dir), "--target", "dmiasim_python", "-j", jobs],
                       check=True, env=env)
        built = sorted((build_dir / "python" / "dmiasim").glob("_dmiasim*" + sysconfig.get_config_var("EXT_SUFFIX")))
        if not built:
            fail(f"the build in {build_dir} made no _dmiasim{sysconfig.get_config_var('EXT_SUFFIX')}: it was configured "
                 f"for another Python ({cache_value(build_dir, 'Python_EXECUTABLE')}); unset DMIASIM_BUILD_DIR or "
                 "point it at a build for this interpreter")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


class BuildPyWithScenarios(build_py):
    """The package's Python files, stubs and py.typed, plus scenarios/ as dmiasim/scenarios."""

    def run(self):
        super().run()
        dest = pathlib.Path(self.build_lib) / "dmiasim" / "scenarios"
        if dest.exists():
            shutil.rmtree(dest)
        shutil.copytree(ROOT / "scenarios", dest)


# Offline there is no index to fetch these from: say which interpreter lacks what, and the fix.
_missing = [m for m in ("numpy", "wheel") if importlib.util.find_spec(m) is None]
if _missing:
    fail(f"{sys.executable} cannot import {' and '.join(_missing)}; make the venv with Debian's interpreter and "
         "packages: `/usr/bin/python3 -m venv --system-site-packages .venv`, then "
         "`.venv/bin/python -m pip install --no-build-isolation .`")

# setuptools' own build folders go under build/pip, beside CMake's trees (never over them).
(ROOT / "build" / "pip").mkdir(parents=True, exist_ok=True)

setup(
    version=version(),
    packages=["dmiasim"],
    package_dir={"dmiasim": "python/dmiasim"},
    package_data={"dmiasim": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("dmiasim._dmiasim", sources=[])],
    cmdclass={"build_ext": CMakeBuild, "build_py": BuildPyWithScenarios},
    options={"build": {"build_base": "build/pip"}, "egg_info": {"egg_base": "build/pip"}},
    zip_safe=False,
)
