"""`pip install .`: builds the Python package `lfgen` with the project's CMake build and installs
it. Offline, with Debian's setuptools: pip install --no-build-isolation . (in a venv made with
--system-site-packages, so that Debian's numpy is seen, or with --break-system-packages for
Debian's own python3). The CMake build folder is LFGEN_BUILD_DIR (default: build/, so that a
`make build` already done is reused)."""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    """Runs cmake for the lfgen_python target and copies the built package into the wheel."""

    def build_extension(self, ext):
        build = os.path.abspath(os.environ.get("LFGEN_BUILD_DIR", os.path.join(ROOT, "build")))
        jobs = os.environ.get("LFGEN_JOBS", str(os.cpu_count() or 1))
        if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
            subprocess.check_call(
                ["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                 f"-DPython_EXECUTABLE={sys.executable}", "-DLFGEN_BUILD_BENCH=OFF"]
            )
        subprocess.check_call(["cmake", "--build", build, "-j", jobs, "--target", "lfgen_python"])
        built = os.path.join(build, "python", "lfgen")
        dest = os.path.dirname(os.path.abspath(self.get_ext_fullpath(ext.name)))
        os.makedirs(dest, exist_ok=True)
        for name in os.listdir(built):
            if name.endswith((".so", ".py", ".pyi")) or name == "py.typed":
                shutil.copy2(os.path.join(built, name), os.path.join(dest, name))


setup(
    name="lfgen",
    version="0.1.0",
    description="Low-fidelity environments and curriculum schema transfer for RL (Gymnasium API)",
    packages=["lfgen"],
    package_dir={"lfgen": "python/lfgen"},
    package_data={"lfgen": ["*.pyi", "py.typed"]},
    ext_modules=[Extension("lfgen._lfgen", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    install_requires=["numpy"],
    python_requires=">=3.9",
    zip_safe=False,
)
