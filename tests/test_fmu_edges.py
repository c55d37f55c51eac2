"""The FMU at its edges: what a host may do wrong, and what it gets back (an FMI status and a logged
message, never a crash, nothing already computed lost).

* doStep with a negative, NaN or infinite step size or a NaN communication point: fmi2Discard;
* doStep after fmi2Terminate: refused (fmi2Discard with an error message) until fmi2Reset;
* fmi2SetFMUstate with a corrupted or foreign serialised state (garbage bytes, another version's
  format, engine arrays of another shape, another FMU's variables): refused with an error message,
  the instance keeps its state. pythonfmu turns any exception in fmi2SetFMUstate into fmi2Fatal, so
  fmi2SetFMUstate itself returns fmi2OK and the refusal's status is the next doStep's fmi2Discard,
  until a valid state is set or the instance is reset;
* theta0, B1, A1 beyond +-90 deg: fmi2Discard naming the input and the allowed range.

Every case ends by repairing the mistake and checking the instance then runs exactly as one that
never saw it (the same outputs, bit for bit).

The last tests hold both FMUs, the Python one and the native (C) one, to the same contract (a status
other than fmi2OK, a message, nothing lost); the native FMU refuses a corrupted state already at
fmi2DeSerializeFMUstate with fmi2Error, which pythonfmu cannot.
"""

from __future__ import annotations

import io
import json
import math

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")

from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import FMU2Slave, fmi2Discard, fmi2Error, fmi2OK  # noqa: E402

from rotor_fmu.fmu.batch import capturing_callbacks  # noqa: E402
from rotor_fmu.fmu.entry import state_from_bytes  # noqa: E402

H = 0.01


class Slave:
    """One instance of the reduced rotor's FMU through fmpy, its messages captured."""

    def __init__(self, built, name):
        _, self.md, unzipdir = built
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.real_out = [
            v.valueReference for v in self.md.modelVariables if v.causality == "output" and v.type == "Real"
        ]
        self.messages = []
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(callbacks=capturing_callbacks(self.messages), loggingOn=True)
        self.start()

    def start(self):
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def step(self, t, h=H):
        """The doStep status (fmi2OK, or the status of the exception fmpy raises)."""
        try:
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        except FMICallException as exc:
            return exc.status
        return fmi2OK

    def outputs(self):
        return self.fmu.getReal(self.real_out)

    def logged(self, status, *words):
        return any(s == status and all(w in m for w in words) for s, _, m in self.messages)

    def free(self):
        self.fmu.terminate()
        self.fmu.fmi2FreeInstance(self.fmu.component)


@pytest.fixture
def pair(reduced_fmu, request):
    """An instance to abuse and a clean one, both 5 steps in."""
    a, b = Slave(reduced_fmu, f"edge-{request.node.name}"[:60]), Slave(reduced_fmu, "clean")
    for k in range(5):
        assert a.step(k * H) == b.step(k * H) == fmi2OK
    yield a, b
    for s in (a, b):
        s.free()


def same_from_here(a, b, t, n=3):
    for k in range(n):
        assert a.step(t + k * H) == b.step(t + k * H) == fmi2OK
    assert a.outputs() == b.outputs()


@pytest.mark.parametrize(
    "t, h", [(0.05, -H), (0.05, float("nan")), (0.05, float("inf")), (float("nan"), H), (0.05, -math.inf)]
)
def test_a_bad_step_is_discarded_and_loses_nothing(pair, t, h):
    a, b = pair
    before = a.outputs()
    assert a.step(t, h) == fmi2Discard
    assert a.logged(fmi2Discard, "expected finite values and a step size >= 0")
    assert a.outputs() == before
    same_from_here(a, b, 0.05)


def test_do_step_after_terminate_is_refused_until_reset(pair):
    a, b = pair
    before = a.outputs()
    a.fmu.terminate()
    assert a.step(0.05) == fmi2Discard
    assert a.logged(fmi2Error, "after fmi2Terminate", "fmi2Reset")
    assert a.outputs() == before  # the engine did not move
    a.fmu.reset()
    a.start()
    b.fmu.reset()
    b.start()
    same_from_here(a, b, 0.0)


def serialised(slave):
    state = slave.fmu.getFMUstate()
    data = bytes(slave.fmu.serializeFMUstate(state))
    slave.fmu.freeFMUstate(state)
    return data


def tampered(data: bytes, change) -> bytes:
    """The serialised state (an .npz of the engine arrays and a JSON record) with ``change`` applied
    to its (meta, arrays)."""
    with np.load(io.BytesIO(data), allow_pickle=False) as z:
        arrays = {k: z[k].copy() for k in z.files}
    meta = json.loads(arrays.pop("meta").tobytes().decode())
    change(meta, arrays)
    buf = io.BytesIO()
    np.savez(buf, meta=np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8), **arrays)
    return buf.getvalue()


def _other_version(meta, arrays):
    meta["format"] = "rotor-fmu-state-0"


def _three_blades(meta, arrays):
    arrays["beta"] = arrays["beta"][:, :3]
    arrays["beta_dot"] = arrays["beta_dot"][:, :3]


def _another_fmus_variables(meta, arrays):
    meta["values"]["flux_capacitor"] = 1.21
    del meta["values"]["theta0"]


def _no_engine_ring(meta, arrays):
    del arrays["ring"]


def _ints(meta, arrays):
    arrays["state"] = np.nan_to_num(arrays["state"], posinf=0.0, neginf=0.0).astype(np.int64)


@pytest.mark.parametrize(
    "corrupt, words",
    [
        (lambda d: d[: len(d) // 2], "unreadable"),
        (lambda d: b"PK\x03\x04" + bytes(range(256)) * 8, "unreadable"),
        (lambda d: b"", "unreadable"),
        (lambda d: tampered(d, _other_version), "unreadable"),
        (lambda d: tampered(d, _three_blades), "engine array beta"),
        (lambda d: tampered(d, _another_fmus_variables), "variables differ"),
        (lambda d: tampered(d, _no_engine_ring), "unreadable"),
        (lambda d: tampered(d, _ints), "engine array state"),
    ],
    ids=[
        "truncated",
        "garbage",
        "empty",
        "other-version",
        "three-blade-arrays",
        "other-variables",
        "no-ring",
        "integers",
    ],
)
def test_a_corrupted_or_foreign_state_is_refused_and_changes_nothing(pair, corrupt, words):
    a, b = pair
    good = serialised(a)
    assert state_from_bytes(good)["sim"] is not None  # a complete state to start from
    before = a.outputs()
    state = a.fmu.deSerializeFMUstate(corrupt(good))
    a.fmu.setFMUstate(state)  # fmi2OK: pythonfmu cannot return fmi2Error here (see the docstring)
    a.fmu.freeFMUstate(state)
    assert a.logged(fmi2Error, "fmi2SetFMUstate refused", words), a.messages[-3:]
    assert a.outputs() == before
    assert a.step(0.05) == fmi2Discard  # the refusal's status, before any result from a wrong state
    assert a.logged(fmi2Discard, "the last fmi2SetFMUstate was refused")
    assert a.outputs() == before
    # a valid state of this FMU clears the refusal: the run goes on from it
    valid = a.fmu.deSerializeFMUstate(good)
    a.fmu.setFMUstate(valid)
    a.fmu.freeFMUstate(valid)
    same_from_here(a, b, 0.05)


def test_a_refused_state_is_cleared_by_reset(pair):
    a, b = pair
    state = a.fmu.deSerializeFMUstate(b"not a state")
    a.fmu.setFMUstate(state)
    a.fmu.freeFMUstate(state)
    assert a.step(0.05) == fmi2Discard
    for s in (a, b):
        s.fmu.reset()
        s.start()
    same_from_here(a, b, 0.0)


def test_a_state_serialised_by_this_module_round_trips(pair):
    """The tampering above starts from a state the checks accept (so the refusals are the
    tampering's): re-encoding an unchanged state restores the same trajectory."""
    a, b = pair
    good = serialised(a)
    again = tampered(good, lambda meta, arrays: None)
    for k in range(3):  # b moves on, then takes a's state
        assert b.step(0.05 + k * H) == fmi2OK
    assert b.outputs() != a.outputs()
    state = b.fmu.deSerializeFMUstate(again)
    b.fmu.setFMUstate(state)
    b.fmu.freeFMUstate(state)
    assert not b.logged(fmi2Error, "refused")
    same_from_here(a, b, 0.05)


@pytest.mark.parametrize(
    "name, value",
    [("theta0", 90.5), ("theta0", -120.0), ("B1", -91.0), ("B1", 180.0), ("A1", 95.0), ("A1", -90.01)],
)
def test_cyclic_and_collective_beyond_90_deg_are_discarded(pair, name, value):
    a, b = pair
    before = a.outputs()
    a.fmu.setReal([a.vr[name]], [value])
    assert a.step(0.05) == fmi2Discard
    assert a.logged(fmi2Discard, f"input {name} = {value:g} deg: allowed -90 .. 90 deg")
    assert a.outputs() == before
    a.fmu.setReal([a.vr[name]], [0.0])  # the default: repaired
    same_from_here(a, b, 0.05)
    # the limits themselves are allowed
    a.fmu.setReal([a.vr[name]], [math.copysign(90.0, value)])
    assert a.step(0.08) == fmi2OK


# ---------------------------------------------------------------- both FMUs, one contract


@pytest.fixture(params=["python", "native"])
def any_pair(request, reduced_fmu):
    built = reduced_fmu if request.param == "python" else request.getfixturevalue("reduced_native_fmu")
    a, b = Slave(built, f"any-{request.node.name}"[:60]), Slave(built, "clean")
    for k in range(5):
        assert a.step(k * H) == b.step(k * H) == fmi2OK
    yield a, b
    for s in (a, b):
        s.free()


def test_both_fmus_discard_a_bad_step_or_input_and_lose_nothing(any_pair):
    a, b = any_pair
    before = a.outputs()
    for t, h in ((0.05, -H), (0.05, float("nan"))):
        assert a.step(t, h) != fmi2OK
        assert a.messages and a.messages[-1][0] != fmi2OK
    a.fmu.setReal([a.vr["B1"]], [-95.0])
    assert a.step(0.05) == fmi2Discard
    assert a.logged(fmi2Discard, "input B1 = -95 deg: allowed -90 .. 90 deg")
    assert a.outputs() == before
    a.fmu.setReal([a.vr["B1"]], [0.0])
    same_from_here(a, b, 0.05)


def test_both_fmus_refuse_a_step_after_terminate(any_pair):
    a, _ = any_pair
    before = a.outputs()
    n = len(a.messages)
    a.fmu.terminate()
    assert a.step(0.05) != fmi2OK
    assert any(s >= fmi2Discard for s, _, _ in a.messages[n:])
    assert a.outputs() == before


def test_both_fmus_refuse_a_corrupted_state_and_keep_theirs(any_pair):
    a, b = any_pair
    good = serialised(a)
    before = a.outputs()
    n = len(a.messages)
    try:
        state = a.fmu.deSerializeFMUstate(good[: len(good) // 2])
    except FMICallException as exc:  # the native FMU: refused here
        assert exc.status == fmi2Error
    else:  # the Python FMU: refused at fmi2SetFMUstate, its status the next step's
        a.fmu.setFMUstate(state)
        a.fmu.freeFMUstate(state)
        assert a.step(0.05) == fmi2Discard
    assert any(s == fmi2Error for s, _, _ in a.messages[n:]), a.messages[n:]
    assert a.outputs() == before
    valid = a.fmu.deSerializeFMUstate(good)  # its own state is still welcome
    a.fmu.setFMUstate(valid)
    a.fmu.freeFMUstate(valid)
    same_from_here(a, b, 0.05)
