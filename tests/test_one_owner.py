"""Facts with one owner: verdict codes and input limits are the same wherever they are used."""

import math

import pytest

from rotor_fmu import tsm
from rotor_fmu.errors import InputError
from rotor_fmu.limits import HUB_RATE_LIMITS, INPUT_LIMITS
from rotor_fmu.simulation import CaseInputs
from rotor_fmu.verdicts import FAILURES, Verdict


def test_kernel_codes_are_the_verdict_enum():
    assert [tsm.RUNNING, tsm.STEADY, tsm.FLAP_DIVERGENCE, tsm.ROTOR_STALL, tsm.OVERSPEED, tsm.TIMEOUT] == [
        int(v) for v in Verdict
    ]
    assert {int(v): v.label for v in Verdict} == tsm.STATUS_NAMES
    assert set(FAILURES) == {"flap_divergence", "rotor_stall", "overspeed"}
    assert Verdict.from_label("steady") is Verdict.STEADY
    with pytest.raises(InputError, match="allowed: running, steady"):
        Verdict.from_label("stable")


BASE = {"theta0_deg": 0.0, "b1_deg": 0.0, "alpha_s_deg": 5.0, "v_fts": 100.0}


@pytest.mark.parametrize("name", sorted(INPUT_LIMITS))
def test_case_inputs_enforce_every_limit_at_its_edges(name):
    """Just inside each bound is accepted, just outside refused with a message naming the input."""
    lim = INPUT_LIMITS[name]
    inside = [lim.low if lim.low_inclusive else math.nextafter(lim.low, math.inf)]
    outside = [math.nextafter(lim.low, -math.inf) if lim.low_inclusive else lim.low, math.nan]
    if math.isfinite(lim.high):
        inside.append(lim.high)
        outside.append(math.nextafter(lim.high, math.inf))
    for value in inside:
        CaseInputs(**{**BASE, name: value}).checked()
    for value in outside:
        with pytest.raises(InputError, match=name):
            CaseInputs(**{**BASE, name: value}).checked()


def test_fmu_declares_the_engine_limits():
    """The FMU's inputs carry the engine's limits in modelDescription.xml (min/max)."""
    pytest.importorskip("pythonfmu")
    import xml.etree.ElementTree as ET

    from rotor_fmu.fmu.build import complete_model_description
    from rotor_fmu.fmu.slave import INPUTS

    xml = ["<fmiModelDescription><CoSimulation/><ModelVariables>"]
    for v in INPUTS:
        xml.append(f'<ScalarVariable name="{v.name}" causality="input"><Real/></ScalarVariable>')
    xml.append("</ModelVariables><ModelStructure/></fmiModelDescription>")
    root = ET.fromstring(complete_model_description("".join(xml).encode()))
    for sv in root.find("ModelVariables"):
        v = next(v for v in INPUTS if v.name == sv.get("name"))
        lim = {**INPUT_LIMITS, **HUB_RATE_LIMITS}[v.key]  # the hub rates: not CaseInputs fields
        real = sv.find("Real")
        assert float(real.get("min")) == lim.low
        assert (real.get("max") is None) == (not math.isfinite(lim.high))


def test_public_api_names_resolve_lazily():
    """Every name of rotor_fmu.__all__ resolves; importing rotor_fmu alone loads no engine module."""
    import subprocess
    import sys

    import rotor_fmu

    for name in rotor_fmu.__all__:
        assert getattr(rotor_fmu, name) is not None
    code = "import sys, rotor_fmu; print(sorted(m for m in sys.modules if m.startswith('rotor_fmu.')))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
    with pytest.raises(AttributeError, match="no attribute 'Simulator'"):
        rotor_fmu.Simulator  # noqa: B018
