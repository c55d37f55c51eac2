"""Build of the C kernel (rotor_fmu/kernel/*.c) as a plain shared library the engine loads with
ctypes: `pip install -e .` compiles it with the system C compiler. Everything else about the
package is in pyproject.toml.

Flags: -O3, C99; contraction of multiply-adds off (-ffp-contract=off: the same bits on every
x86-64, with or without FMA units); -fno-math-errno and -fno-trapping-math, which change no
result (the kernel reads neither errno nor the floating-point exception flags) but let the element
loops vectorise (tests/test_kernel.py checks the bits against a plain `cc -O0` build of the same
sources); OpenMP when the compiler has it (the batched march over cases), else serial. No other
fast-math flag: NaN must reach the verdict checks, and no reassociation.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

KERNEL = Path("rotor_fmu") / "kernel"
SOURCES = [str(KERNEL / name) for name in ("tsm_kernel.c", "section.c", "inflow.c")]
HEADERS = [str(KERNEL / name) for name in ("tsm_kernel.h", "tsm_layout.h", "tsm_internal.h")]


def _compiles_with(compiler, flags: list[str]) -> bool:
    """Whether the compiler compiles and links a small OpenMP program with these flags."""
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "omp.c"
        src.write_text("#include <omp.h>\nint main(void) { return omp_get_max_threads() > 0 ? 0 : 1; }\n")
        try:
            objs = compiler.compile([str(src)], output_dir=tmp, extra_postargs=flags)
            compiler.link_executable(objs, str(Path(tmp) / "omp"), extra_postargs=flags)
        except Exception:  # noqa: BLE001 - any failure means: no OpenMP
            return False
    return True


class BuildKernel(build_ext):
    """build_ext for a library without Python symbols: the C flags chosen per compiler."""

    def build_extensions(self):
        ctype = self.compiler.compiler_type
        if ctype == "msvc":
            flags, link = ["/O2", "/fp:precise", "/openmp"], []
        else:
            flags = ["-O3", "-std=c99", "-ffp-contract=off", "-fno-math-errno", "-fno-trapping-math"]
            flags += ["-Wall", "-Wextra"]
            link = ["-lm"]
            if os.environ.get("ROTOR_FMU_NO_OPENMP", "") in ("", "0") and _compiles_with(
                self.compiler, ["-fopenmp"]
            ):
                flags.append("-fopenmp")
                link.append("-fopenmp")
            else:
                print(
                    "rotor-fmu: the C compiler has no OpenMP; the kernel marches cases serially",
                    file=sys.stderr,
                )
        for ext in self.extensions:
            ext.extra_compile_args = flags
            ext.extra_link_args = link
        super().build_extensions()

    def get_export_symbols(self, ext):
        return []  # no PyInit_ function: the library is loaded by ctypes, not imported


class BuildPy(build_py):
    """The package's modules, and the repository's airfoil tables (tables/*.c81, their one copy)
    into the built package's data folder: an installed, not editable, rotor_fmu finds a rotor
    file's table there by name (RotorConfig.table_path), as an editable one finds it in tables/."""

    def run(self):
        super().run()
        data = Path(self.build_lib) / "rotor_fmu" / "data"
        data.mkdir(parents=True, exist_ok=True)
        for table in sorted(Path("tables").glob("*.c81")):
            shutil.copy2(table, data / table.name)


if shutil.which("cc") is None and shutil.which("gcc") is None and os.name != "nt":
    print("rotor-fmu: no C compiler (cc/gcc) on the PATH; the kernel cannot be built", file=sys.stderr)

setup(
    ext_modules=[Extension("rotor_fmu.kernel._tsm_kernel", sources=SOURCES, depends=HEADERS)],
    cmdclass={"build_ext": BuildKernel, "build_py": BuildPy},
)
