"""Batch runs of the AutorotatingRotor FMU through fmpy, spread over processes by Dask.

This is the pattern of fmpy's own parameter-variation example
(``fmpy/examples/parameter_variation.py``): the FMU is extracted once, the cases are
split into chunks (a ``dask.bag``), and each chunk instantiates the FMU once; for every
case it resets the FMU, sets its parameters and inputs, initialises it and steps it.
With the parameter ``stop_at_verdict`` = true the FMU is the seed's TSM run (sec. 3.1):
each case ends at its verdict, the one ``rotor-fmu case`` and ``rotor-fmu sweep`` give.

>>> from rotor_fmu.fmu.batch import run_fmu_cases
>>> from rotor_fmu.simulation import CaseInputs
>>> rows = run_fmu_cases("fmus/AutorotatingRotor.fmu",
...                      [CaseInputs(0.0, 0.0, 10.0, 200.0), CaseInputs(-2.0, 0.0, 10.0, 200.0)])
>>> [r["status"] for r in rows]            # doctest: +SKIP
['steady', 'steady']
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

from ..errors import InputError, RotorFmuError
from ..simulation import CaseInputs
from .variables import INPUT_FIELDS, VERDICT_NAMES

RESULT_OUTPUTS = (
    "rpm",
    "thrust_avg",
    "lift",
    "drag",
    "lift_to_drag",
    "power",
    "torque_avg",
    "mu",
    "lambda",
    "CT",
    "beta_max",
    "beta_min",
    "a0",
    "a1",
    "b1",
)
_VERDICTS = VERDICT_NAMES
_INPUT_NAMES = INPUT_FIELDS  # FMU input -> CaseInputs field


def capturing_callbacks(messages: list):
    """fmpy callbacks whose logger appends (status, category, message) to ``messages``.

    fmpy's own logger proxy (fmpy.logging.addLoggerProxy, which formats printf-style messages)
    keeps one target for the whole process, so with several instances every message would go to
    the last one; it is not used. The FMU's messages have no format arguments, only '%%' for '%'.
    """
    from fmpy import calloc, free
    from fmpy.fmi2 import (
        fmi2CallbackAllocateMemoryTYPE,
        fmi2CallbackFreeMemoryTYPE,
        fmi2CallbackFunctions,
        fmi2CallbackLoggerTYPE,
    )

    def logger(component, instance_name, status, category, message):
        text = (message or b"").decode("utf-8", "replace").replace("%%", "%")
        messages.append((int(status), (category or b"").decode("utf-8", "replace"), text))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    return callbacks


def _set_values(fmu, variables, values: dict):
    """Set values by name; ``variables``: name -> (type, value reference)."""
    for name, value in values.items():
        kind, vr = variables[name]
        if kind == "Real":
            fmu.setReal([vr], [float(value)])
        elif kind == "Integer":
            fmu.setInteger([vr], [int(value)])
        elif kind == "Boolean":
            fmu.setBoolean([vr], [bool(value)])
        else:
            fmu.setString([vr], [str(value)])


def simulate_chunk(items, fmu_args, variables, parameters, step_size_s, t_max_s):
    """Dask worker: run the (index, case) pairs of one chunk through one FMU instance."""
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave

    messages = []
    fmu = FMU2Slave(**fmu_args)
    fmu.instantiate(callbacks=capturing_callbacks(messages), loggingOn=True)
    out_vrs = [variables[n][1] for n in RESULT_OUTPUTS]
    verdict_vr = variables["verdict"][1]
    rows = []
    try:
        for k, (index, case) in enumerate(items):
            if k:
                fmu.reset()
            del messages[:]
            fmu.setupExperiment(startTime=0.0)
            _set_values(fmu, variables, dict(parameters, stop_at_verdict=True))
            fmu.enterInitializationMode()
            inputs = {
                name: getattr(case, field)
                for name, field in _INPUT_NAMES.items()
                if getattr(case, field) is not None
            }
            _set_values(fmu, variables, inputs)
            fmu.exitInitializationMode()
            t, verdict, note = 0.0, 0, ""
            n_steps = int(math.ceil(t_max_s / step_size_s + 1e-9)) + 1
            for n in range(n_steps):
                try:
                    fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step_size_s)
                except FMICallException as exc:
                    note = next((m for s, _, m in reversed(messages) if s >= 2), str(exc))
                    verdict = -1
                    break
                t = (n + 1) * step_size_s
                verdict = fmu.getInteger([verdict_vr])[0]
                if verdict != 0:
                    break
            row = {
                "index": index,
                "status": _VERDICTS.get(verdict, "discarded"),
                "t_verdict_s": t,
                "note": note,
            }
            row.update(zip(RESULT_OUTPUTS, fmu.getReal(out_vrs), strict=True))
            row.update({f"input_{f}": getattr(case, f) for f in _INPUT_NAMES.values()})
            rows.append(row)
        fmu.terminate()
    finally:
        fmu.fmi2FreeInstance(fmu.component)  # as fmpy's example: free the instance, then the library
        try:
            import fmpy

            fmpy.freeLibrary(fmu.dll._handle)
        except Exception:  # noqa: BLE001
            pass
    return rows


def run_fmu_cases(
    fmu_path: str | Path,
    cases,
    *,
    parameters: dict | None = None,
    step_size_s: float = 0.01,
    n_chunks: int | None = None,
    scheduler="processes",
    progress: bool = False,
) -> list[dict]:
    """Run every case through the FMU to its verdict (``stop_at_verdict`` = true), on Dask.

    ``parameters``: FMU parameter values (e.g. ``{"criteria.t_max_s": 20.0}``); ``scheduler``: a
    dask scheduler name ("processes", "threads", "synchronous") or a ``distributed.Client``.
    Returns one dict per case, in the order of ``cases``: ``status`` (the verdict, or "discarded"
    with the FMU's message in ``note``), ``t_verdict_s`` (the communication point at which the
    verdict showed), the outputs of :data:`RESULT_OUTPUTS` and the inputs as ``input_*``.
    """
    import dask.bag as db
    import fmpy
    from fmpy import read_model_description

    fmu_path = Path(fmu_path)
    if not fmu_path.is_file():
        raise InputError(f"FMU {str(fmu_path)!r}: not found (build it with `rotor-fmu build-fmu`)")
    cases = [c.checked() if isinstance(c, CaseInputs) else c for c in cases]
    if not cases:
        raise InputError("no cases to run")
    if not (step_size_s > 0 and math.isfinite(step_size_s)):
        raise InputError(f"step_size_s = {step_size_s!r}: expected a number > 0")
    md = read_model_description(str(fmu_path))
    variables = {v.name: v for v in md.modelVariables}
    parameters = dict(parameters or {})
    for name in parameters:
        if name not in variables or variables[name].causality != "parameter":
            allowed = ", ".join(v.name for v in md.modelVariables if v.causality == "parameter")
            raise InputError(f"parameter {name!r}: not a parameter of the FMU; allowed: {allowed}")
    t_max = float(parameters.get("criteria.t_max_s", variables["criteria.t_max_s"].start))
    unzipdir = fmpy.extract(str(fmu_path))
    try:
        fmu_args = {
            "guid": md.guid,
            "modelIdentifier": md.coSimulation.modelIdentifier,
            "unzipDirectory": unzipdir,
        }
        n_chunks = n_chunks or min(len(cases), 16)
        bag = db.from_sequence(list(enumerate(cases)), npartitions=n_chunks)
        plain = {name: (v.type, v.valueReference) for name, v in variables.items()}
        task = bag.map_partitions(simulate_chunk, fmu_args, plain, parameters, step_size_s, t_max)
        if isinstance(scheduler, str):
            if progress:
                from dask.diagnostics import ProgressBar

                with ProgressBar():
                    rows = task.compute(scheduler=scheduler)
            else:
                rows = task.compute(scheduler=scheduler)
        else:
            rows = scheduler.compute(task).result()
    except FileNotFoundError as exc:
        raise RotorFmuError(f"FMU batch: {exc}") from None
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
    return sorted(rows, key=lambda r: r["index"])
