"""The one FMU variable table (rotor_fmu.fmu.variables): its C header is what it generates, it
imports neither pythonfmu nor numpy, and its limits, fields, keys and verdict codes are the engine's."""

import dataclasses
import math
import subprocess
import sys

import pytest

from rotor_fmu import tsm
from rotor_fmu.errors import InputError
from rotor_fmu.fmu import variables as fv
from rotor_fmu.limits import INPUT_LIMITS
from rotor_fmu.simulation import REVOLUTION_KEYS, STEP_KEYS, CaseInputs


def test_committed_c_header_is_what_the_table_generates():
    assert fv.C_HEADER.read_text() == fv.c_header(), "run: python -m rotor_fmu.fmu.variables"


def test_the_table_imports_neither_pythonfmu_nor_numpy():
    code = (
        "import sys, rotor_fmu.fmu.variables; "
        "print(sorted(m for m in ('pythonfmu', 'numpy') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_inputs_are_the_case_fields_and_outputs_the_engine_keys():
    fields = {f.name for f in dataclasses.fields(CaseInputs)}
    assert set(fv.INPUT_FIELDS.values()) == fields == set(INPUT_LIMITS)
    assert set(fv.OUTPUT_KEYS.values()) == set(STEP_KEYS + REVOLUTION_KEYS)
    names = [v.name for v in fv.VARIABLES]
    assert len(names) == len(set(names))
    assert [v.value_reference for v in fv.VARIABLES] == list(range(len(names)))


def test_verdict_codes_are_the_kernels():
    assert fv.VERDICT_NAMES == tsm.STATUS_NAMES
    assert fv.c_header().count("RF_VERDICT_") == len(tsm.STATUS_NAMES)


@pytest.mark.parametrize("name", list(fv.INPUT_FIELDS))
def test_engine_and_fmu_share_each_limit(name):
    """At each end of each range: just inside passes both checks, just outside fails both."""
    field = fv.INPUT_FIELDS[name]
    lo, hi, lo_incl = fv.INPUT_LIMITS[name]
    base = {"theta0_deg": 0.0, "b1_deg": 0.0, "alpha_s_deg": 10.0, "v_fts": 200.0}
    probes = [(lo, lo_incl), (math.nextafter(lo, -math.inf), False), (math.nextafter(lo, math.inf), True)]
    if math.isfinite(hi):
        probes += [(hi, True), (math.nextafter(hi, math.inf), False)]
    probes += [(math.nan, False), (math.inf, False)]
    for value, allowed in probes:
        case = CaseInputs(**dict(base, **{field: value}))
        assert (fv.input_problem(name, value) is None) == allowed, (name, value)
        if allowed:
            case.checked()
        else:
            with pytest.raises(InputError, match=field):
                case.checked()


def test_the_native_model_handles_every_variable_of_the_table():
    """A variable added to the table needs its line in the native model (rotor_fmu/fmu/sources/
    rotor_model.c): an input passed to the kernel, a parameter to its set-up, an output computed.
    Each variable's value reference name must appear there, else the native FMU would declare it and
    leave it at its start value."""
    source = (fv.C_HEADER.parent / "rotor_model.c").read_text()
    names = {v.name: fv._c_name(v.name) for v in fv.VARIABLES}
    # RF_VR_x directly, or REAL(x) (the model's shorthand for a Real parameter's value)
    missing = [n for n, c in names.items() if f"RF_VR_{c}" not in source and f"REAL({c})" not in source]
    assert missing == [], f"rotor_model.c does not use: {missing}"
