"""``rotor-fmu build-fmu``: pack the AutorotatingRotor slave into an FMI 2.0 co-simulation FMU
(and, beside it, the native AutorotatingRotorNative FMU: :mod:`rotor_fmu.fmu.native`).

pythonfmu's builder packs the slave module (:mod:`rotor_fmu.fmu.entry`, as
``resources/AutorotatingRotor.py``), pythonfmu itself and its binaries (linux64, win64);
this module stages what else travels in the FMU's resources and then completes the
model description, which pythonfmu leaves without units:

* ``rotor_fmu_code/rotor_fmu/``: the rotor_fmu package (every .py file and its data),
  ``rotor_fmu_code/CODE_ID``: the package's hash (see :mod:`rotor_fmu.fmu.entry`);
* ``rotor.json``: the rotor the FMU was built with (the parameters' start values);
* ``tables/<name>.c81``: its airfoil table, unless the rotor uses the linear section.

The model description gets ``UnitDefinitions`` (SI base-unit exponents and factors of
ft, slug, lbf, hp, deg, rpm, ...), a ``TypeDefinitions`` entry per quantity and unit,
``declaredType``/``unit`` on every Real variable, input ranges, and the
``InitialUnknowns`` FMI 2.0 requires for outputs with initial = calculated.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

from .. import __version__
from ..errors import InputError, RotorFmuError
from ..rotor import RotorConfig, load_config

DEFAULT_OUT_DIR = "fmus"


def _pythonfmu():
    try:
        from pythonfmu import FmuBuilder
    except ImportError:
        raise RotorFmuError("build-fmu needs pythonfmu: pip install 'rotor-fmu[fmu]'") from None
    return FmuBuilder


def build_fmu(
    out_dir: str | Path = DEFAULT_OUT_DIR,
    cfg: RotorConfig | None = None,
    rotor_file: str | Path | None = None,
) -> Path:
    """Write the AutorotatingRotor FMU (FMI 2.0 co-simulation, pythonfmu) for a rotor.

    Parameters
    ----------
    out_dir : str or Path
        Where ``AutorotatingRotor.fmu`` goes (created if missing).
    cfg : RotorConfig, optional
        The rotor whose parameters are the FMU's start values.
    rotor_file : str or Path, optional
        A rotor file instead of ``cfg``; neither: the seed's Table 1 rotor.

    Returns
    -------
    Path
        The FMU's path.
    """
    builder = _pythonfmu()  # before the slave's import, which needs pythonfmu too
    from ..airfoil import section_from_config
    from . import entry as fmu_entry
    from . import slave as fmu

    if cfg is None:
        cfg = load_config(rotor_file)
    out_dir = Path(out_dir)
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        probe = out_dir / f".write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise InputError(f"--out {str(out_dir)!r}: cannot write there ({exc.strerror})") from None
    section_from_config(cfg)  # the table exists and reads (InputError/C81FormatError otherwise)
    package_dir = Path(fmu_entry.__file__).resolve().parent.parent  # rotor_fmu/
    target = out_dir / f"{fmu.MODEL_NAME}.fmu"

    with tempfile.TemporaryDirectory(prefix="rotor-fmu-build-") as tmp:
        stage = Path(tmp) / "stage"
        code = stage / fmu_entry.CODE_DIR
        (code / fmu_entry.PACKAGE).mkdir(parents=True)
        for f in fmu_entry.packaged_files(package_dir):
            dst = code / fmu_entry.PACKAGE / f.relative_to(package_dir)
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(f, dst)
        (code / fmu_entry.CODE_ID_FILE).write_text(fmu_entry.code_id(package_dir) + "\n")
        project_files = [code, stage / fmu.CONFIG_FILE]
        table = None
        if not cfg.airfoil.is_linear:
            src = cfg.table_path()
            table = f"tables/{src.name}"
            (stage / "tables").mkdir()
            shutil.copy2(src, stage / table)
            project_files.append(stage / "tables")
        (stage / fmu.CONFIG_FILE).write_text(json.dumps(fmu.config_to_dict(cfg, table=table), indent=1))
        script = stage / f"{fmu.MODEL_NAME}.py"
        shutil.copy2(fmu_entry.__file__, script)

        built = Path(tmp) / "out"
        had_path = list(sys.path)
        try:
            path = builder.build_FMU(
                script,
                dest=built,
                project_files=project_files,
                canGetAndSetFMUstate=True,
                canSerializeFMUstate=True,
            )
        finally:
            sys.path[:] = had_path  # pythonfmu leaves the script's folder on sys.path
            sys.modules.pop(fmu.MODEL_NAME, None)
        _rewrite_model_description(Path(path), complete_model_description)
        tmp_target = target.with_name(f".{target.name}.{os.getpid()}.tmp")
        shutil.copyfile(path, tmp_target)
        os.replace(tmp_target, target)
    return target


def complete_model_description(xml: bytes) -> bytes:
    """Units, declared types, input ranges and initial unknowns (see the module docstring)."""
    from .variables import INPUT_LIMITS, VARIABLES

    root = ET.fromstring(xml)
    specs = {v.name: v for v in VARIABLES}
    variables = root.find("ModelVariables")
    used = []
    for sv in variables:
        spec = specs[sv.get("name")]
        real = sv.find("Real")
        if real is None or spec.unit is None:
            continue
        real.set("declaredType", spec.declared_type)
        real.set("unit", spec.unit)
        used.append(spec)
        if spec.name in INPUT_LIMITS:
            lo, hi, _ = INPUT_LIMITS[spec.name]
            real.set("min", f"{lo:.16g}")
            if hi != float("inf"):
                real.set("max", f"{hi:.16g}")
    unit_defs, type_defs = unit_and_type_definitions(used)
    position = list(root).index(root.find("CoSimulation")) + 1
    root.insert(position, unit_defs)
    root.insert(position + 1, type_defs)

    structure = root.find("ModelStructure")
    outputs = structure.find("Outputs")
    if outputs is not None and structure.find("InitialUnknowns") is None:
        initial = ET.SubElement(structure, "InitialUnknowns")
        for unknown in outputs:
            ET.SubElement(initial, "Unknown", index=unknown.get("index"))
    root.set("generationTool", f"rotor-fmu {__version__} ({root.get('generationTool')})")
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def unit_and_type_definitions(variables) -> tuple[ET.Element, ET.Element]:
    """The UnitDefinitions and TypeDefinitions elements of these variables' units and declared types
    (SI base-unit exponents and factors, rotor_fmu.fmu.variables.UNITS)."""
    from .variables import UNITS

    used_units, used_types = [], {}
    for spec in variables:
        if spec.unit is None:
            continue
        if spec.unit not in used_units:
            used_units.append(spec.unit)
        used_types[spec.declared_type] = (spec.quantity, spec.unit)
    unit_defs = ET.Element("UnitDefinitions")
    for name in used_units:
        exponents, factor = UNITS[name]
        unit = ET.SubElement(unit_defs, "Unit", name=name)
        base = {k: str(v) for k, v in exponents.items()}
        if factor != 1.0:
            base["factor"] = f"{factor:.16g}"
        ET.SubElement(unit, "BaseUnit", base)
    type_defs = ET.Element("TypeDefinitions")
    for type_name, (quantity, unit) in used_types.items():
        simple = ET.SubElement(type_defs, "SimpleType", name=type_name)
        ET.SubElement(simple, "Real", quantity=quantity, unit=unit)
    return unit_defs, type_defs


def _rewrite_model_description(fmu_path: Path, transform) -> None:
    with zipfile.ZipFile(fmu_path) as zin:
        items = [(info, zin.read(info)) for info in zin.infolist()]
    tmp = fmu_path.with_name(fmu_path.name + ".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
        for info, data in items:
            if info.filename == "modelDescription.xml":
                data = transform(data)
            zout.writestr(info, data, compress_type=zipfile.ZIP_DEFLATED)
    os.replace(tmp, fmu_path)


def cli_main(args) -> int:
    """``rotor-fmu build-fmu [--out DIR] [--rotor FILE] [--only native|python]``: both FMUs, side
    by side, or one of them (the native one needs no Python package beyond numpy, only a C
    compiler)."""
    from .native import build_native_fmu

    cfg = load_config(args.rotor)
    only = getattr(args, "only", None)
    if only != "native":
        print(build_fmu(args.out, cfg=cfg))
    if only != "python":
        print(build_native_fmu(args.out, cfg=cfg))
    return 0
