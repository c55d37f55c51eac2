"""The AutorotatingRotor FMU: the TSM engine behind FMI 2.0 co-simulation (pythonfmu).

:class:`AutorotatingRotor` is a :class:`pythonfmu.Fmi2Slave`. It holds one
:class:`rotor_fmu.simulation.Simulation` with one case and no physics of its own:
every number it outputs comes from the engine (seed sec. 2). ``rotor-fmu build-fmu``
(:mod:`rotor_fmu.fmu.build`) packs it, with the rotor_fmu code and the airfoil
table, into ``AutorotatingRotor.fmu``.

FMI behaviour
-------------
* ``do_step(t, h)`` marches the engine at its fixed internal step ``criteria.dt_s``
  (seed sec. 2.2.1) to the engine time nearest ``t + h`` (the engine clock runs from
  the experiment's start time). A communication step that is not a multiple of dt
  ends within dt/2 of the communication point and the error never accumulates: the
  trajectory is that of the fixed-step engine whatever the communication grid.
* Inputs set before ``do_step`` act on every engine step of that communication step.
* ``reset`` returns to the state after instantiation (pythonfmu builds a new instance).
* The FMU state (``fmi2GetFMUstate``) is the whole engine state (``Simulation.snapshot``:
  blade angles and rates, inflow states, revolution accumulators, the steady-window
  ring buffer, the verdict) plus this class's own (inputs, parameters, last outputs,
  the engine clock's origin): restoring it reproduces the same trajectory exactly.
  It also serialises (numpy arrays, no pickle).
* No Python exception ever leaves a method that pythonfmu calls: pythonfmu turns one
  into ``fmi2Fatal`` and discards the instance. Bad inputs (NaN or infinite values,
  V < 0, rho <= 0, ...), bad parameters and a Mach number beyond the airfoil table make
  ``do_step`` return False, which pythonfmu reports as ``fmi2Discard``, with a log
  message naming the variable and its value (pythonfmu forwards log messages only
  when the host switches logging on). The engine state is then left as it was at
  the start of the step.
* Flap divergence, rotor stall and overspeed freeze the engine (its verdict, seed
  sec. 3.1) and set ``diverged``; every output keeps a finite value: a value that
  is not finite is replaced by the last finite value of that output (0 before it
  had one, e.g. the revolution averages during the first revolution).

Two modes (parameter ``stop_at_verdict``): false (default), co-simulation: a steady
rotor keeps marching and follows its inputs; true, the seed's TSM run: the case
freezes at its first verdict (steady, flap divergence, rotor stall, overspeed, or
timeout at ``criteria.t_max_s``), exactly as ``rotor-fmu case`` and the sweeps.

Axes and signs (shaft axes, as the engine): x forward (towards psi = 180 deg), y to
starboard, z down the shaft. Hub forces are the blades' aerodynamic forces on the hub;
hub_Mx (roll, positive right side down) and hub_My (pitch, positive nose up) come
from the hinge shear at the hinge offset; hub_Mz = 0 (a free-wheeling rotor).
"""

from __future__ import annotations

import dataclasses
import json
import math
import operator
import re
from functools import partial
from pathlib import Path

from pythonfmu import (
    Boolean,
    DefaultExperiment,
    Fmi2Causality,
    Fmi2Initial,
    Fmi2Slave,
    Fmi2Variability,
    Integer,
    Real,
    String,
)
from pythonfmu.enums import Fmi2Status

from .. import __version__, tsm
from ..errors import RotorFmuError
from ..rotor import RotorConfig, config_from_dict, config_to_dict, load_config
from ..simulation import REVOLUTION_KEYS, STEP_KEYS, CaseInputs, Simulation
from ..units import DEG, RPM
from ..verdicts import NAMES as VERDICT_NAMES
from .entry import state_from_bytes, state_to_bytes
from .variables import (  # noqa: F401 - re-exported: the names fmu users have imported from here
    BY_NAME,
    CONFIG_FILE,
    DEFAULT_INPUTS,
    DEFAULT_STEP_S,
    DEFAULT_STOP_TIME_S,
    DISCRETE_OUTPUTS,
    FAILURES,
    INPUT_FIELDS,
    INPUT_LIMITS,
    INPUTS,
    MODEL_NAME,
    OUTPUTS,
    PARAMETERS,
    REAL_OUTPUTS,
    UNITS,
    VARIABLES,
    VERDICT_CODES,
    Variable,
    input_problem,
    parameter_starts,
    variables_markdown,
)

# The variable table (names, units, value references, limits, verdict codes): rotor_fmu.fmu.variables
_REAL_OUTPUTS = REAL_OUTPUTS
_DISCRETE_OUTPUTS = DISCRETE_OUTPUTS
_DIVERGED, _VERDICT, _MACH_CLAMPED = 1, 2, 3  # in _DISCRETE_OUTPUTS (steady first)
_OUTPUT_NAMES = tuple(v.name for v in _REAL_OUTPUTS + _DISCRETE_OUTPUTS)
# the Real outputs in their order from Simulation.step_values + Simulation.revolution_values
_REAL_ORDER = operator.itemgetter(*((STEP_KEYS + REVOLUTION_KEYS).index(v.key) for v in _REAL_OUTPUTS))
_INPUT_LIMITS = INPUT_LIMITS  # name: (low, high, low_inclusive)


# ---------------------------------------------------------------- configuration <-> dict


_parameter_defaults = parameter_starts


def _fmu_message(exc: Exception) -> str:
    """An engine message with the rotor file's [section] key written as the FMU's section.key."""
    return re.sub(r"\[(\w+)\] (\w+)", r"\1.\2", str(exc))


# ---------------------------------------------------------------- the slave


class AutorotatingRotor(Fmi2Slave):
    """A rotor in forward autorotation, time-marched by the TSM (seed sec. 2)."""

    author = "rotor-fmu"
    description = (
        "Rotor in forward autorotation: the transient simulation method (TSM) of the seed paper, "
        "blade flapping and free rotor speed with Pitt/Peters inflow"
    )
    version = __version__
    license = "MIT"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.modelName = MODEL_NAME
        self.default_experiment = DefaultExperiment(
            start_time=0.0, stop_time=DEFAULT_STOP_TIME_S, step_size=DEFAULT_STEP_S
        )
        res = kwargs.get("resources")
        self._resources = Path(res) if res else None
        self._base = self._load_base()
        air = self._base["air"]
        self._values = dict(
            DEFAULT_INPUTS, rho=float(air["density_slugft3"]), speed_of_sound=float(air["speed_of_sound_fts"])
        )
        self._values.update(_parameter_defaults(self._base))
        # the outputs, in variable order: what get_real, get_boolean and get_integer index
        rpm0 = float(self._values["criteria.initial_rpm"])
        self._real_out = [{"rpm": rpm0, "Omega": rpm0 * RPM}.get(v.name, 0.0) for v in _REAL_OUTPUTS]
        self._discrete_out = [False, False, 0, 0]
        self._out_pos: dict[str, dict[int, int]] = {"Real": {}, "Boolean": {}, "Integer": {}}  # vr -> index
        self._input_names: dict[int, str] = {}  # vr -> name
        self._sim: Simulation | None = None
        self._sim_params: dict | None = None
        self._applied: CaseInputs | None = None
        self._inputs_dirty = True  # an input was set since the last step
        self._accepted: tuple | None = None  # the input values _applied was checked from
        self._revolution_key = None  # (revolutions, status) of the last revolution values
        self._revolution: list | None = None  # Simulation.revolution_values then
        self._check_mach = False  # a table's last Mach discards a step (clamp_mach false)
        self._half_dt = 0.0  # how far the engine clock may be from the host's
        self._t0 = 0.0
        self._started = False  # the engine clock's origin is fixed by the first step
        self._config_error: str | None = None
        self._reported: str = "running"
        self._terminated = False  # fmi2Terminate was called: no more steps (fmi2Reset makes a new instance)
        self._refused_state: str | None = None  # why the last fmi2SetFMUstate was refused
        for v in VARIABLES:
            if v.name in self._values or v.causality == "output":
                self._register(v)

    # ---- variables
    def _register(self, v: Variable):
        cls = {"Real": Real, "Integer": Integer, "Boolean": Boolean, "String": String}[v.type]
        if v.causality == "output":
            values, i = (
                (self._real_out, _REAL_OUTPUTS.index(v))
                if v.type == "Real"
                else (self._discrete_out, _DISCRETE_OUTPUTS.index(v))
            )
            getter = partial(values.__getitem__, i)
            variability = Fmi2Variability.continuous if v.type == "Real" else Fmi2Variability.discrete
            var = cls(
                v.name,
                causality=Fmi2Causality.output,
                variability=variability,
                initial=Fmi2Initial.calculated,
                description=v.description,
                getter=getter,
            )
        elif v.causality == "input":
            var = cls(
                v.name,
                causality=Fmi2Causality.input,
                variability=Fmi2Variability.continuous,
                description=v.description,
                getter=partial(self._values.__getitem__, v.name),
                setter=partial(self._set_input, v.name),
            )
        else:
            var = cls(
                v.name,
                causality=Fmi2Causality.parameter,
                variability=Fmi2Variability.fixed,
                initial=Fmi2Initial.exact,
                description=v.description,
                getter=partial(self._values.__getitem__, v.name),
                setter=partial(self._set_parameter, v.name),
            )
        self.register_variable(var, nested=False)
        if v.causality == "output":
            self._out_pos[v.type][var.value_reference] = i
        elif v.causality == "input":
            self._input_names[var.value_reference] = v.name

    # pythonfmu's get_* and set_* call one getter or setter per variable; these read the outputs
    # straight from their lists and set the inputs straight into their dict. Anything else
    # (parameters, a value reference of another type: TypeError) goes to pythonfmu's own.
    def _get_outputs(self, values, kind, vrs, base):
        positions = self._out_pos[kind]
        try:
            return [values[positions[vr]] for vr in vrs]
        except KeyError:
            return base(self, vrs)

    def get_real(self, vrs):
        return self._get_outputs(self._real_out, "Real", vrs, Fmi2Slave.get_real)

    def get_boolean(self, vrs):
        return self._get_outputs(self._discrete_out, "Boolean", vrs, Fmi2Slave.get_boolean)

    def get_integer(self, vrs):
        return self._get_outputs(self._discrete_out, "Integer", vrs, Fmi2Slave.get_integer)

    def set_real(self, vrs, values):
        """What _set_input does for each input; anything else as pythonfmu's (which sets the values
        before the first one it cannot set, then raises)."""
        names = self._input_names
        try:
            updates = [(names[vr], x) for vr, x in zip(vrs, values)]
        except KeyError:
            return super().set_real(vrs, values)
        if updates:
            self._values.update(updates)
            self._inputs_dirty = True

    def _set_input(self, name, value):
        self._values[name] = value
        self._inputs_dirty = True

    def _set_parameter(self, name, value):
        self._values[name] = value
        if self._sim is not None:
            self.log(
                f"parameter {name} = {value!r} set after initialization: it takes effect after a reset",
                Fmi2Status.warning,
            )

    def _load_base(self) -> dict:
        if self._resources is not None and (self._resources / CONFIG_FILE).is_file():
            return json.loads((self._resources / CONFIG_FILE).read_text())
        return config_to_dict(load_config())

    # ---- FMI calls (none of them may raise: pythonfmu would make the instance fatal)
    def setup_experiment(self, start_time, stop_time=None, tolerance=None):
        try:
            self._t0 = float(start_time)
            self._started = True
        except Exception:  # noqa: BLE001 - never let an exception reach pythonfmu
            pass

    def exit_initialization_mode(self):
        try:
            self._ensure_sim()
        except Exception as exc:  # noqa: BLE001
            self._fail(f"initialization failed: {exc}")

    def terminate(self):
        try:
            self._terminated = True
        except Exception:  # noqa: BLE001
            pass

    def do_step(self, current_time, step_size):
        try:
            if self._terminated:
                self.log(
                    f"do_step at t = {current_time!r} s after fmi2Terminate: the instance is terminated "
                    "(fmi2Reset it to run again)",
                    Fmi2Status.error,
                )
                return False
            if self._refused_state is not None:
                self.log(
                    f"do_step at t = {current_time!r} s discarded: the last fmi2SetFMUstate was refused "
                    f"({self._refused_state}); set a state of this FMU or fmi2Reset",
                    Fmi2Status.discard,
                )
                return False
            return self._do_step(float(current_time), float(step_size))
        except Exception as exc:  # noqa: BLE001
            self._fail(f"step at t = {current_time:g} s failed: {type(exc).__name__}: {exc}")
            return False

    # ---- the work
    def _config(self) -> RotorConfig:
        data = json.loads(json.dumps(self._base))
        for name, value in self._values.items():
            var = _VARS_BY_NAME[name]
            if var.config_key is None:
                continue
            sec, key = var.config_key.split(".")
            if isinstance(value, float) and not math.isfinite(value):
                raise RotorFmuError(f"parameter {name} = {value!r}: expected a finite number")
            if sec == "airfoil":
                continue
            data[sec][key] = value
        table = str(self._values.get("airfoil.table", ""))
        if table:
            data["airfoil"] = {"table": table}
        else:
            data["airfoil"] = {
                "linear": {
                    "lift_slope_per_rad": self._values["airfoil.lift_slope_per_rad"],
                    "drag": self._values["airfoil.drag"],
                }
            }
        base_dir = self._resources if self._resources is not None else Path.cwd()
        return config_from_dict(data, source=f"{MODEL_NAME} parameters", base_dir=base_dir)

    def _params_now(self) -> dict:
        return {k: v for k, v in self._values.items() if _VARS_BY_NAME[k].causality == "parameter"}

    def _ensure_sim(self):
        """Build the engine from the parameters (once: parameters are fixed after initialization)."""
        if self._sim is not None or self._config_error is not None:
            return
        params = self._params_now()
        try:
            cfg = self._config()
            default = CaseInputs(0.0, 0.0, 10.0, 200.0)
            sim = Simulation(
                [default],
                cfg,
                continuous=not bool(params["stop_at_verdict"]),
                hub_motion=bool(params["hub_motion"]),
            )
        except RotorFmuError as exc:
            self._config_error = _fmu_message(exc)
            self.log(self._config_error, Fmi2Status.error)
            return
        self._sim, self._sim_params, self._applied, self._accepted = sim, params, default, None
        self._inputs_dirty, self._revolution_key = True, None
        # fixed with the other parameters at initialization
        self._check_mach = math.isfinite(sim.section.mach_max) and not bool(params["clamp_mach"])
        self._half_dt = 0.5 * cfg.criteria.dt_s
        sim.advance(0.0)  # the engine's first call (it loads the C kernel's library) here, not in a step
        self._update_outputs()

    def _check_inputs(self) -> tuple[CaseInputs | None, str | None]:
        vals = self._values
        for name in _INPUT_LIMITS:
            problem = input_problem(name, vals[name])
            if problem is not None:
                return None, problem
        case = CaseInputs(**{field: float(vals[name]) for name, field in INPUT_FIELDS.items()})
        try:
            return case.checked(), None
        except RotorFmuError as exc:
            return None, f"inputs: {exc}"

    def _do_step(self, t, h) -> bool:
        sim = self._sim
        if sim is None:
            self._ensure_sim()
            sim = self._sim
            if sim is None:
                self.log(f"no step: {self._config_error}", Fmi2Status.discard)
                return False
        if not (math.isfinite(t) and math.isfinite(h) and h >= 0.0):
            self.log(
                f"do_step(currentCommunicationPoint = {t!r}, communicationStepSize = {h!r}): "
                "expected finite values and a step size >= 0",
                Fmi2Status.discard,
            )
            return False
        if not self._started:
            self._t0, self._started = t, True
        if self._inputs_dirty:
            vals = self._values
            raw = tuple([vals[v.name] for v in INPUTS])
            # the values of the last check that passed, set again (hosts set inputs every step), pass
            # again; a bool equal to one of them (True == 1.0) would not
            if raw != self._accepted or bool in map(type, raw):
                case, problem = self._check_inputs()
                if problem is not None:
                    self.log(f"step at t = {t:g} s discarded: {problem}", Fmi2Status.discard)
                    return False
                if case != self._applied:
                    sim.set_case(0, case)  # acts from the next engine step (seed sec. 2.2.1 marching)
                    self._applied, self._revolution_key = case, None
                rates = (float(vals["p_hub"]), float(vals["q_hub"]))
                if not sim.hub_motion and rates != (0.0, 0.0):
                    self.log(
                        f"step at t = {t:g} s discarded: p_hub, q_hub = {rates[0]:g}, {rates[1]:g} rad/s "
                        "need the parameter hub_motion = true (the seed's eq. 1 has no shaft rates)",
                        Fmi2Status.discard,
                    )
                    return False
                if sim.hub_motion:
                    sim.set_hub_rates(0, *rates)  # after set_case, which zeroes them
                self._accepted = raw
            self._inputs_dirty = False
        t_engine, clamped_before, _, _ = sim.progress(0)
        if abs(t - self._t0 - t_engine) > self._half_dt and not self._frozen():
            self.log(
                f"do_step at t = {t:g} s but the engine is at t = {self._t0 + t_engine:g} s: it marches "
                f"on to t + h = {t + h:g} s",
                Fmi2Status.warning,
            )
        check_mach = self._check_mach
        if check_mach:
            sim.checkpoint()
        sim.advance(t + h - self._t0)
        s = sim.state[0].tolist()
        if check_mach and sim.progress(0, s)[1] > clamped_before:
            sim.rewind()
            self.log(self._mach_message(t, self._applied), Fmi2Status.discard)
            return False
        self._update_outputs(s)
        return True

    def _frozen(self) -> bool:
        """The engine no longer marches: a failure verdict, or any verdict with stop_at_verdict."""
        out = self._discrete_out
        return out[_DIVERGED] or (bool(self._sim_params["stop_at_verdict"]) and out[_VERDICT] != 0)

    def _mach_message(self, t, case: CaseInputs) -> str:
        r = self._sim.cfg.rotor.radius_ft
        omega = self._sim.step_values(0)[0]  # rad/s (STEP_KEYS[0])
        tip = (omega * r + case.v_fts * math.cos(case.alpha_s_deg * DEG)) / case.speed_of_sound_fts
        return (
            f"step at t = {t:g} s discarded: Mach number beyond the airfoil table (its last Mach is "
            f"{self._sim.section.mach_max:g}; advancing tip about {tip:.3f} with V = {case.v_fts:g} "
            "ft/s, "
            f"rpm = {omega / RPM:.1f}, speed_of_sound = {case.speed_of_sound_fts:g} ft/s); "
            "set clamp_mach = true to clamp to the table's last Mach instead"
        )

    def _update_outputs(self, s: list | None = None):
        """The outputs after a step (s: the engine's state row as a list): Simulation.step_values, and
        Simulation.revolution_values (averages, flapping harmonics, lift and drag, which also depend
        on alpha_s and V), computed again only when a revolution has completed, the inputs have
        changed or the status has."""
        sim = self._sim
        if s is None:
            s = sim.state[0].tolist()
        t_engine, n_clamped, revolutions, code = sim.progress(0, s)
        key = (revolutions, code)
        changed = key != self._revolution_key
        if changed:
            self._revolution_key = key
            self._revolution = sim.revolution_values(0, s)
        new = _REAL_ORDER(sim.step_values(0, s) + self._revolution)
        out = self._real_out
        if math.isfinite(sum(new)):  # a finite sum: every value is finite
            out[:] = new
        else:  # a value that is not finite keeps the last finite one
            out[:] = [x if math.isfinite(x) else last for x, last in zip(new, out)]
        self._discrete_out[_MACH_CLAMPED] = n_clamped
        if not changed:
            return
        status = VERDICT_NAMES[code]
        self._discrete_out[:_MACH_CLAMPED] = (status == "steady", status in FAILURES, VERDICT_CODES[status])
        if status != self._reported:
            if status in FAILURES:
                o = self._outputs_dict()
                self.log(
                    f"{status.replace('_', ' ')} at t = {self._t0 + t_engine:.3f} s "
                    f"(rpm {o['rpm']:.1f}, beta_1 {o['beta_1']:.2f} deg): the rotor is frozen, "
                    "diverged = true",
                    Fmi2Status.warning,
                )
            self._reported = status

    def log(self, msg, status=Fmi2Status.ok, category=None, debug=None):
        """pythonfmu's log; '%' doubled: FMI hosts treat a message as a printf format string."""
        super().log(str(msg).replace("%", "%%"), status, category)

    def _fail(self, message: str):
        try:
            self.log(message, Fmi2Status.error)
        except Exception:  # noqa: BLE001
            pass

    # ---- FMU state: the whole engine state and this instance's own
    def _outputs_dict(self) -> dict:
        return dict(zip(_OUTPUT_NAMES, self._real_out + self._discrete_out))

    def _get_fmu_state(self):
        try:
            return {
                "values": dict(self._values),
                "outputs": self._outputs_dict(),
                "applied": dataclasses.asdict(self._applied) if self._applied else None,
                "t0": self._t0,
                "started": self._started,
                "reported": self._reported,
                "sim": self._sim.snapshot() if self._sim is not None else None,
            }
        except Exception as exc:  # noqa: BLE001
            self._fail(f"fmi2GetFMUstate failed: {exc}")
            return {}

    _STATE_KEYS = ("values", "outputs", "applied", "t0", "started", "reported", "sim")

    def _state_problem(self, state) -> str | None:
        """Why ``state`` is not a state of this FMU (None: it is). Checked before anything changes."""
        if not isinstance(state, dict) or not state:
            return "not a state of this FMU (unreadable, or its fmi2GetFMUstate had failed)"
        missing = [k for k in self._STATE_KEYS if k not in state]
        if missing:
            return f"not a state of this FMU (no {', '.join(missing)})"
        values, outputs = state["values"], state["outputs"]
        if not isinstance(values, dict) or set(values) != set(self._values):
            return "a state of another FMU (its variables differ)"
        if not isinstance(outputs, dict) or set(outputs) != set(_OUTPUT_NAMES):
            return "a state of another FMU (its outputs differ)"
        snap = state["sim"]
        if snap is not None:
            if not isinstance(snap, dict) or any(
                k not in snap for k in ("state", "beta", "beta_dot", "ring", "inputs", "cases")
            ):
                return "not a state of this FMU (its engine state is incomplete)"
            blades = values.get("rotor.blades", self._base["rotor"]["blades"])
            if isinstance(blades, bool) or not isinstance(blades, int | float) or blades != int(blades):
                return f"a state of another FMU (rotor.blades = {blades!r})"
            blades = int(blades)
            shapes = {
                "state": (1, tsm.N_STATE),
                "beta": (1, blades),
                "beta_dot": (1, blades),
                "ring": (1, tsm.N_RING, 4),
                "inputs": (1, tsm.N_INPUTS),
            }
            for key, shape in shapes.items():
                a = snap[key]
                if getattr(a, "shape", None) != shape or str(getattr(a, "dtype", "")) != "float64":
                    return f"a state of another FMU or version (engine array {key} is not {shape} floats)"
            if not (isinstance(snap["cases"], list) and len(snap["cases"]) == 1):
                return "not a state of this FMU (one case expected)"
        return None

    def _set_fmu_state(self, state):
        """Restore a state of fmi2GetFMUstate. A state that is not one of this FMU's (corrupted bytes,
        another FMU's, another version's) is refused with an error message and changes nothing; as
        pythonfmu turns any exception here into fmi2Fatal, the refusal's status comes from the next
        doStep (fmi2Discard) until a valid state is set or the instance is reset."""
        try:
            problem = self._state_problem(state)
            if problem is None:
                saved = self._instance_state()
                try:
                    self._apply_fmu_state(state)
                except Exception as exc:  # noqa: BLE001 - refused: back to where it was
                    self._restore_instance_state(saved)
                    problem = f"it could not be applied: {type(exc).__name__}: {exc}"
            if problem is not None:
                self._refused_state = problem
                self.log(
                    f"fmi2SetFMUstate refused: {problem}; the instance keeps its state", Fmi2Status.error
                )
                return
            self._refused_state = None
        except Exception as exc:  # noqa: BLE001
            self._fail(f"fmi2SetFMUstate failed: {exc}")

    def _instance_state(self) -> dict:
        names = (
            "_sim", "_sim_params", "_config_error", "_applied", "_accepted", "_t0", "_started",
            "_reported", "_inputs_dirty", "_revolution_key", "_revolution", "_check_mach", "_half_dt",
        )  # fmt: skip
        saved = {k: getattr(self, k) for k in names}
        saved["values"] = dict(self._values)
        saved["real_out"], saved["discrete_out"] = list(self._real_out), list(self._discrete_out)
        saved["snapshot"] = self._sim.snapshot() if self._sim is not None else None
        return saved

    def _restore_instance_state(self, saved: dict):
        self._values.clear()
        self._values.update(saved.pop("values"))
        self._real_out[:] = saved.pop("real_out")
        self._discrete_out[:] = saved.pop("discrete_out")
        snapshot = saved.pop("snapshot")
        for k, v in saved.items():
            setattr(self, k, v)
        if self._sim is not None and snapshot is not None:
            self._sim.restore(snapshot)

    def _apply_fmu_state(self, state):
        self._values.clear()
        self._values.update(state["values"])
        params = self._params_now()
        if state["sim"] is None:  # saved before initialization
            self._sim, self._config_error = None, None
        elif self._sim is None or params != self._sim_params:
            self._sim, self._config_error = None, None
            self._ensure_sim()
            if self._sim is None:
                raise RotorFmuError(f"its parameters do not make a rotor ({self._config_error})")
        if self._sim is not None and state["sim"] is not None:
            snap = dict(state["sim"])
            snap["cases"] = [CaseInputs(**c) if isinstance(c, dict) else c for c in snap["cases"]]
            self._sim.restore(snap)
        self._applied = CaseInputs(**state["applied"]) if state["applied"] else None
        self._accepted = None
        self._t0, self._started, self._reported = state["t0"], state["started"], state["reported"]
        outputs = state["outputs"]
        self._real_out[:] = [outputs[v.name] for v in _REAL_OUTPUTS]
        self._discrete_out[:] = [outputs[v.name] for v in _DISCRETE_OUTPUTS]
        self._inputs_dirty, self._revolution_key = True, None

    # serialisation (fmi2SerializeFMUstate): numpy arrays and JSON, see rotor_fmu.fmu.entry
    _fmu_state_to_bytes = staticmethod(state_to_bytes)
    _fmu_state_from_bytes = staticmethod(state_from_bytes)


_VARS_BY_NAME = BY_NAME
