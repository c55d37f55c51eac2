"""The AutorotatingRotor FMU's slave module: which copy of rotor_fmu the FMU runs.

``rotor-fmu build-fmu`` copies this file into the FMU as ``resources/AutorotatingRotor.py``
and the rotor_fmu code it was built with into ``resources/rotor_fmu_code/rotor_fmu/``
with its hash in ``resources/rotor_fmu_code/CODE_ID``. pythonfmu imports this module
(named ``AutorotatingRotor``) and instantiates the Fmi2Slave class it finds here, with
the instance's resources folder; that stand-in returns an instance of
:class:`rotor_fmu.fmu.AutorotatingRotor` from the code of that folder. The rules:

1. If the host process has already imported a ``rotor_fmu`` whose code is byte for byte
   the FMU's (same CODE_ID), the FMU runs that one: nothing is loaded twice and the compiled
   kernel is shared.
2. Otherwise the FMU runs its own copy under a private name (``_rotor_fmu_<CODE_ID>``), so
   that it never mixes with a different rotor_fmu the host may have: an FMU always runs
   the code it was built with. The copy runs from a per-user cache folder
   (``$ROTOR_FMU_CACHE_DIR``, else ``$XDG_CACHE_HOME/rotor-fmu`` or ``~/.cache/rotor-fmu``,
   else the temporary folder), checked against CODE_ID on every load. Most hosts unpack an
   FMU into a new folder each time: from a fixed folder, Python's bytecode cache of the
   first load serves every later one. When no folder is writable it runs from the
   unpacked resources.

Only the standard library is used here; the package itself needs numpy and its compiled C kernel.
Imported under its own name (``rotor_fmu.fmu.entry``), this module only provides
:func:`code_id` and :func:`packaged_files` to the builder.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import os
import shutil
import sys
import tempfile
import uuid
from pathlib import Path

MODEL_NAME = "AutorotatingRotor"
PACKAGE = "rotor_fmu"
CODE_DIR = "rotor_fmu_code"
CODE_ID_FILE = "CODE_ID"


def packaged_files(package_dir: Path) -> list[Path]:
    """The package's files that travel in the FMU: every .py file, the data folder and the C kernel
    (its sources and the library built from them for this platform)."""
    package_dir = Path(package_dir)
    files = {p for p in package_dir.rglob("*.py") if "__pycache__" not in p.parts}
    for folder, patterns in (("data", ("*",)), ("kernel", ("*.c", "*.h", "_tsm_kernel*"))):
        if (package_dir / folder).is_dir():
            files.update(p for pat in patterns for p in (package_dir / folder).glob(pat) if p.is_file())
    return sorted(files)


def code_id(package_dir: Path) -> str:
    """sha256 over the packaged files' relative paths and bytes."""
    package_dir = Path(package_dir)
    h = hashlib.sha256()
    for p in packaged_files(package_dir):
        h.update(p.relative_to(package_dir).as_posix().encode() + b"\0")
        h.update(p.read_bytes() + b"\0")
    return h.hexdigest()


def _cache_roots() -> list[Path]:
    roots = []
    if os.environ.get("ROTOR_FMU_CACHE_DIR"):
        roots.append(Path(os.environ["ROTOR_FMU_CACHE_DIR"]))
    try:
        xdg = os.environ.get("XDG_CACHE_HOME")
        roots.append((Path(xdg) if xdg else Path.home() / ".cache") / "rotor-fmu")
    except (KeyError, RuntimeError):  # no home directory
        pass
    user = os.getuid() if hasattr(os, "getuid") else "user"
    roots.append(Path(tempfile.gettempdir()) / f"rotor-fmu-{user}")
    return roots


def _stable_copy(src: Path, cid: str) -> Path:
    """The package copied once into a cache folder named by its CODE_ID (see the module docstring)."""
    for root in _cache_roots():
        dst = root / "fmu-code" / cid[:32] / PACKAGE
        try:
            if (dst / "__init__.py").is_file() and code_id(dst) == cid:
                return dst
            dst.parent.mkdir(parents=True, exist_ok=True)
            tmp = dst.parent / f".{PACKAGE}-{os.getpid()}-{uuid.uuid4().hex[:8]}"
            shutil.copytree(src, tmp, ignore=shutil.ignore_patterns("__pycache__"))
            if dst.exists():  # a damaged copy: replace it
                shutil.rmtree(dst, ignore_errors=True)
            try:
                os.rename(tmp, dst)
            except OSError:  # another process got there first
                shutil.rmtree(tmp, ignore_errors=True)
            if code_id(dst) == cid:
                return dst
        except OSError:
            continue
    return src


STATE_FORMAT = "rotor-fmu-state-1"
_STATE_ARRAYS = ("state", "beta", "beta_dot", "ring", "inputs")


def state_to_bytes(state: dict) -> bytes:
    """An FMU state (see rotor_fmu.fmu.slave) as bytes: its arrays as .npy records and the rest as JSON, in
    one .npz; no pickle either way. Never raises (pythonfmu would make the instance fatal): an
    unserialisable state gives b"", which deserialises to an empty state."""
    try:
        import dataclasses
        import io
        import json

        import numpy as np

        meta = {k: v for k, v in state.items() if k != "sim"}
        meta["format"] = STATE_FORMAT
        arrays = {}
        snap = state.get("sim")
        if snap is not None:
            arrays = {k: np.asarray(snap[k]) for k in _STATE_ARRAYS}
            meta["cases"] = [c if isinstance(c, dict) else dataclasses.asdict(c) for c in snap["cases"]]
        buf = io.BytesIO()
        np.savez(buf, meta=np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8), **arrays)
        return buf.getvalue()
    except Exception:  # noqa: BLE001
        return b""


def state_from_bytes(data: bytes) -> dict:
    """The inverse of :func:`state_to_bytes` (cases as dicts). Never raises: bad bytes give {}."""
    try:
        import io
        import json

        import numpy as np

        with np.load(io.BytesIO(bytes(data)), allow_pickle=False) as z:
            meta = json.loads(z["meta"].tobytes().decode())
            if meta.pop("format", None) != STATE_FORMAT:
                return {}
            sim = None
            if "state" in z:
                sim = {k: z[k].copy() for k in _STATE_ARRAYS}
                sim["cases"] = meta.pop("cases")
        meta["sim"] = sim
        return meta
    except Exception:  # noqa: BLE001
        return {}


def load_slave_class(resources: Path):
    """The Fmi2Slave class of the FMU whose resources folder is ``resources``."""
    resources = Path(resources)
    code_root = resources / CODE_DIR
    cid = (code_root / CODE_ID_FILE).read_text().strip()
    host = sys.modules.get(PACKAGE)
    if host is not None and getattr(host, "__file__", None):
        try:
            same = code_id(Path(host.__file__).resolve().parent) == cid
        except OSError:
            same = False
        if same:
            return importlib.import_module(f"{PACKAGE}.fmu.slave").AutorotatingRotor
    alias = f"_{PACKAGE}_{cid[:16]}"
    if alias not in sys.modules:
        src = _stable_copy(code_root / PACKAGE, cid)
        spec = importlib.util.spec_from_file_location(
            alias, src / "__init__.py", submodule_search_locations=[str(src)]
        )
        module = importlib.util.module_from_spec(spec)
        sys.modules[alias] = module
        try:
            spec.loader.exec_module(module)
        except BaseException:
            del sys.modules[alias]
            raise
    return importlib.import_module(f"{alias}.fmu.slave").AutorotatingRotor


if __name__ == MODEL_NAME:  # imported by pythonfmu as the FMU's slave module
    from pythonfmu import Fmi2Slave

    class AutorotatingRotor(Fmi2Slave):
        """Stands in for :class:`rotor_fmu.fmu.AutorotatingRotor`: each instance is made by the code in
        its own resources folder. (pythonfmu imports the slave module by name once per process, so an
        FMU unpacked later may get this module as first imported, from another folder: nothing here may
        depend on where this file is.)"""

        def __new__(cls, **kwargs):
            return load_slave_class(Path(kwargs["resources"]))(**kwargs)

        def do_step(self, current_time, step_size):  # never called: instances are the real class
            return False

        # pythonfmu calls these two on the class it found, i.e. on this one
        _fmu_state_to_bytes = staticmethod(state_to_bytes)
        _fmu_state_from_bytes = staticmethod(state_from_bytes)
