"""The native FMU ``AutorotatingRotorNative.fmu``: the TSM kernel in C behind FMI 2.0 co-simulation.

No Python inside: the FMU is the C kernel (``rotor_fmu/kernel/``), the model and FMI plumbing
(``rotor_fmu/fmu/sources/``) and the standard's FMI 2.0 headers, compiled here into
``binaries/linux64/AutorotatingRotorNative.so`` (and ``binaries/win64/...dll`` when the
mingw-w64 cross-compiler is installed), with every source file under ``sources/`` and listed in
the model description's ``SourceFiles`` so that a host (fmpy's ``compile``) can build it for
another platform. Its variables, units, value references, limits and verdict codes are those of
:mod:`rotor_fmu.fmu.variables`, the same as the pythonfmu ``AutorotatingRotor.fmu``.

``resources/`` holds what the C side reads at instantiation:

* ``parameters.txt``: the start value of every input and parameter (the rotor it was built with),
  one ``name value`` line each, and ``name@table x0 v0 x1 v1 ...`` for a chord or twist table;
* ``tables/<name>.c81``: the rotor's airfoil table. The native FMU reads it in C
  (``rotor_fmu/fmu/sources/c81_section.c``) into the arrays the kernel takes, exactly as the Python
  engine makes them (:meth:`rotor_fmu.airfoil.Section.kernel_args`), so any C81 table named by
  ``airfoil.table`` gives the engine's numbers.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
import uuid
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from .. import __version__
from ..errors import InputError, RotorFmuError
from ..rotor import RotorConfig, config_to_dict, load_config
from .variables import (
    DEFAULT_INPUTS,
    DEFAULT_STEP_S,
    DEFAULT_STOP_TIME_S,
    INPUT_LIMITS,
    INPUTS,
    NATIVE_MODEL_NAME,
    PARAMETERS,
    VARIABLES,
    native_guid,
    parameter_starts,
)

PACKAGE_DIR = Path(__file__).resolve().parent.parent
NATIVE_DIR = Path(__file__).resolve().parent / "sources"
KERNEL_DIR = PACKAGE_DIR / "kernel"
PARAMETER_FILE = "parameters.txt"
# C flags: those of the kernel's own build (setup.py) that decide the numbers: no contraction of
# multiply-adds, so the FMU computes the engine's bits
C_FLAGS = ("-std=c99", "-O2", "-ffp-contract=off", "-Wall", "-Wextra", "-fvisibility=hidden")
MINGW_CC = "x86_64-w64-mingw32-gcc"
LOG_CATEGORIES = ("logStatusOK", "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal")
DESCRIPTION = (
    "Rotor in forward autorotation: the transient simulation method (TSM) of the seed paper, blade "
    "flapping and free rotor speed with Pitt/Peters inflow (native C, no Python)"
)


def source_files() -> list[Path]:
    """Every file the native FMU is built from: its C sources and headers, the kernel's, the FMI
    2.0 headers (and their licence). They travel flat in the FMU's sources/."""
    files = sorted(NATIVE_DIR.glob("*.[ch]")) + sorted(KERNEL_DIR.glob("*.[ch]"))
    files += sorted((NATIVE_DIR / "fmi2").glob("*.h"))
    names = [f.name for f in files]
    if len(names) != len(set(names)):
        raise RotorFmuError(f"native FMU sources: two files of one name in {names}")
    if not (KERNEL_DIR / "tsm_kernel.c").is_file():
        raise RotorFmuError(f"native FMU: the C kernel is missing ({KERNEL_DIR / 'tsm_kernel.c'})")
    return files


def _c_sources(files) -> list[str]:
    return [f.name for f in files if f.suffix == ".c"]


def compile_binary(sources_dir: Path, out_path: Path, cc: str | None = None, windows: bool = False) -> Path:
    """Compile the FMU's shared library from the C files in ``sources_dir``."""
    cc = cc or (MINGW_CC if windows else os.environ.get("CC", "cc"))
    c_files = sorted(str(p) for p in Path(sources_dir).glob("*.c"))
    out_path.parent.mkdir(parents=True, exist_ok=True)
    cmd = [cc, *C_FLAGS, "-shared", f"-I{sources_dir}", *c_files, "-o", str(out_path), "-lm"]
    if windows:
        cmd[cmd.index("-fvisibility=hidden")] = "-static-libgcc"
    else:
        cmd[1:1] = ["-fPIC"]
    try:
        run = subprocess.run(cmd, capture_output=True, text=True)
    except FileNotFoundError:
        raise RotorFmuError(f"native FMU: no C compiler {cc!r} on the PATH") from None
    if run.returncode != 0 or run.stderr.strip():
        raise RotorFmuError(f"native FMU: {' '.join(cmd)} failed or warned:\n{run.stderr}")
    return out_path


def _format(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def parameters_text(data: dict) -> str:
    """resources/parameters.txt of a rotor dict (the structure of the rotor file)."""
    starts = parameter_starts(data)
    air = data["air"]
    inputs = dict(
        DEFAULT_INPUTS, rho=float(air["density_slugft3"]), speed_of_sound=float(air["speed_of_sound_fts"])
    )
    lines = ["# start values of AutorotatingRotorNative (name value; name@table r_over_R value ...)"]
    lines += [f"{name} {_format(float(inputs[name]))}" for name in (v.name for v in INPUTS)]
    for v in PARAMETERS:
        if v.name in starts:
            lines.append(f"{v.name} {_format(starts[v.name])}")
        else:  # a chord or twist table
            sec, key = v.config_key.split(".")
            rows = data[sec][key]
            lines.append(f"{v.name} 0.0")
            lines.append(f"{v.name}@table " + " ".join(f"{float(r)!r} {float(x)!r}" for r, x in rows))
    return "\n".join(lines) + "\n"


def model_description(data: dict, source_names: list[str]) -> bytes:
    """modelDescription.xml of the native FMU for a rotor dict."""
    from .build import unit_and_type_definitions

    starts = parameter_starts(data)
    air = data["air"]
    input_starts = dict(
        DEFAULT_INPUTS, rho=float(air["density_slugft3"]), speed_of_sound=float(air["speed_of_sound_fts"])
    )
    root = ET.Element(
        "fmiModelDescription",
        fmiVersion="2.0",
        modelName=NATIVE_MODEL_NAME,
        guid=native_guid(),
        description=DESCRIPTION,
        author="rotor-fmu",
        version=__version__,
        license="MIT",
        generationTool=f"rotor-fmu {__version__}",
        variableNamingConvention="structured",
        numberOfEventIndicators="0",
    )
    cs = ET.SubElement(
        root,
        "CoSimulation",
        modelIdentifier=NATIVE_MODEL_NAME,
        needsExecutionTool="false",
        canHandleVariableCommunicationStepSize="true",
        canInterpolateInputs="false",
        maxOutputDerivativeOrder="0",
        canRunAsynchronuously="false",
        canBeInstantiatedOnlyOncePerProcess="false",
        canNotUseMemoryManagementFunctions="true",
        canGetAndSetFMUstate="true",
        canSerializeFMUstate="true",
        providesDirectionalDerivative="false",
    )
    files = ET.SubElement(cs, "SourceFiles")
    for name in source_names:
        ET.SubElement(files, "File", name=name)
    unit_defs, type_defs = unit_and_type_definitions(VARIABLES)
    root.append(unit_defs)
    root.append(type_defs)
    cats = ET.SubElement(root, "LogCategories")
    for name in LOG_CATEGORIES:
        ET.SubElement(cats, "Category", name=name)
    ET.SubElement(
        root,
        "DefaultExperiment",
        startTime="0.0",
        stopTime=repr(float(DEFAULT_STOP_TIME_S)),
        stepSize=repr(float(DEFAULT_STEP_S)),
    )
    mv = ET.SubElement(root, "ModelVariables")
    outputs = []
    for i, v in enumerate(VARIABLES):
        attrs = {"name": v.name, "valueReference": str(v.value_reference), "causality": v.causality}
        description = v.description
        if v.causality == "parameter" and v.name not in starts:
            description += " (not used: this FMU was built with a table of it, resources/parameters.txt)"
        attrs["description"] = description
        typ = {}
        if v.causality == "input":
            attrs["variability"] = "continuous"
            typ["start"] = repr(float(input_starts[v.name]))
            lo, hi, _ = INPUT_LIMITS[v.name]
            typ["min"] = f"{lo:.16g}"
            if hi != float("inf"):
                typ["max"] = f"{hi:.16g}"
        elif v.causality == "parameter":
            attrs["variability"] = "fixed"
            attrs["initial"] = "exact"
            typ["start"] = _format(starts.get(v.name, 0.0))
        else:
            attrs["variability"] = "continuous" if v.type == "Real" else "discrete"
            attrs["initial"] = "calculated"
            outputs.append(i + 1)
        if v.unit:
            typ = {"declaredType": v.declared_type, "unit": v.unit, **typ}
        sv = ET.SubElement(mv, "ScalarVariable", attrs)
        ET.SubElement(sv, v.type, typ)
    ms = ET.SubElement(root, "ModelStructure")
    out_el = ET.SubElement(ms, "Outputs")
    init_el = ET.SubElement(ms, "InitialUnknowns")
    for index in outputs:
        ET.SubElement(out_el, "Unknown", index=str(index))
        ET.SubElement(init_el, "Unknown", index=str(index))
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def have_mingw() -> bool:
    return shutil.which(MINGW_CC) is not None


def build_native_fmu(
    out_dir: str | Path, cfg: RotorConfig | None = None, rotor_file: str | Path | None = None, windows=None
) -> Path:
    """Write ``out_dir/AutorotatingRotorNative.fmu`` for the rotor ``cfg`` (or ``rotor_file``;
    default: the seed's Table 1 rotor). ``windows``: also a win64 binary (None: when the mingw-w64
    cross-compiler is installed). Returns the FMU's path."""
    from ..airfoil import section_from_config

    if cfg is None:
        cfg = load_config(rotor_file)
    out_dir = Path(out_dir)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"out_dir {str(out_dir)!r}: cannot write there ({exc.strerror})") from None
    section_from_config(cfg)  # the table exists and reads (InputError/C81FormatError otherwise)
    files = source_files()
    target = out_dir / f"{NATIVE_MODEL_NAME}.fmu"
    with tempfile.TemporaryDirectory(prefix="rotor-fmu-native-") as tmp:
        stage = Path(tmp) / "stage"
        sources = stage / "sources"
        sources.mkdir(parents=True)
        for f in files:
            shutil.copy2(f, sources / f.name)
        shutil.copy2(NATIVE_DIR / "fmi2" / "LICENSE.txt", sources / "FMI2-HEADERS-LICENSE.txt")
        resources = stage / "resources"
        resources.mkdir()
        table = None
        if not cfg.airfoil.is_linear:
            src = cfg.table_path()
            table = f"tables/{src.name}"
            (resources / "tables").mkdir()
            shutil.copy2(src, resources / table)
        data = config_to_dict(cfg, table=table)
        (resources / PARAMETER_FILE).write_text(parameters_text(data))
        (stage / "modelDescription.xml").write_bytes(model_description(data, _c_sources(files)))
        compile_binary(sources, stage / "binaries" / "linux64" / f"{NATIVE_MODEL_NAME}.so")
        if windows or (windows is None and have_mingw()):
            compile_binary(sources, stage / "binaries" / "win64" / f"{NATIVE_MODEL_NAME}.dll", windows=True)
        tmp_target = target.with_name(f".{target.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp")
        with zipfile.ZipFile(tmp_target, "w", zipfile.ZIP_DEFLATED) as z:
            for p in sorted(stage.rglob("*")):
                if p.is_file():
                    z.write(p, p.relative_to(stage).as_posix())
        os.replace(tmp_target, target)
    return target
