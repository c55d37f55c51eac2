"""Co-simulation of the JSBSim compound gyroplane with the autorotating rotor.

Three parts, each usable on its own:

* **Rotor backends** (:class:`FmuRotor`, :class:`NativeRotor`): the same inputs
  (:class:`RotorInputs`: theta0, B1, A1, alpha_s in deg, V in ft/s, density, speed of sound, the
  hub's roll and pitch rates in rad/s) and outputs (:class:`RotorOutputs`: rpm, thrust, the seed's
  lift and drag, flapping, hub forces in lbf and moments in lbf.ft in shaft axes, instantaneous
  and averaged over the step, the verdict code). Both run the moving-hub form by default.
  ``FmuRotor`` drives the AutorotatingRotor FMU through fmpy's FMU2Slave API; ``NativeRotor``
  drives :class:`rotor_fmu.simulation.Simulation` in continuous mode (the engine the FMU wraps),
  which keeps tests fast.
* **The mapping** between the airframe and the rotor, all unit and axis conversions in one place
  (:func:`rotor_inflow`, :func:`shaft_to_body`, :func:`body_to_wind_lift_drag`).
* **The loop** (:class:`CoSimulation`): a fixed communication step; each step reads the airframe
  state, lets the controllers act (or a JSBSim script's events), maps it to rotor inputs,
  advances the rotor by one step (inputs held), maps the hub loads averaged over that step to
  body-axis external reactions, writes the rotor's properties (rotor/...) and advances JSBSim by
  the same step (loads held). Rotor first, then airframe: a Gauss-Seidel scheme.

Axes (docs/flight.md has a figure-free walk-through):

* JSBSim body axes: x forward, y starboard, z down; the aircraft's velocity relative to the air
  is (u, v, w) = ``velocities/{u,v,w}-aero-fps``.
* Shaft axes (the engine's, rotor_fmu/tsm.py): x forward, y starboard, z down the shaft; the
  shaft is the body z axis pitched back by the mast tilt ``tau`` (positive tilts the disc back),
  so shaft axes are body axes rotated by ``+tau`` about y:
  ``x_s = (cos tau, 0, -sin tau)``, ``z_s = (sin tau, 0, cos tau)`` in body components.
* The engine's x axis points along the velocity's projection on the disc (psi = 180 deg faces
  the oncoming air). With sideslip that projection is turned by the disc-plane wind azimuth
  ``psi_w = atan2(v_s, u_s)`` from the shaft x axis; the rotor's loads are turned back by
  ``psi_w`` about the shaft z axis before the shaft-to-body rotation.
* Shaft angle of attack (seed Fig. 1): ``alpha_s = atan2(w_s, hypot(u_s, v_s))``; in
  symmetric flight ``alpha_s = alpha + tau`` (fuselage angle of attack plus mast tilt).
"""

from __future__ import annotations

import math
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rotor_fmu.errors import RotorFmuError
from rotor_fmu.fmu.variables import HUB_RATE_FIELDS, INPUT_FIELDS, OUTPUT_KEYS
from rotor_fmu.units import DEG
from rotor_fmu.verdicts import FAILURES, NAMES

AIRCRAFT_ROOT = Path(__file__).resolve().parent  # holds aircraft/compound_gyroplane
AIRCRAFT_NAME = "compound_gyroplane"

# Hub location in JSBSim's structural frame (inches, x aft, y right, z up): must match
# <external_reactions> in the aircraft file (the tests check it does).
HUB_LOCATION_IN = (162.0, 0.0, 100.0)


class FlightError(RotorFmuError):
    """The co-simulation stopped: a rotor step or a JSBSim step failed, or bad set-up."""


# ------------------------------------------------------------------ rotor interface


@dataclass(frozen=True)
class RotorInputs:
    """What the rotor needs each step (deg, ft/s, slug/ft^3; hub rates in rad/s about the
    engine's x and y axes: the body rates and the mast's tilt rate, see :func:`hub_rates`)."""

    theta0_deg: float
    b1_deg: float
    a1_deg: float
    alpha_s_deg: float
    v_fts: float
    density_slugft3: float
    speed_of_sound_fts: float
    p_hub_rad_s: float = 0.0
    q_hub_rad_s: float = 0.0


@dataclass(frozen=True)
class RotorOutputs:
    """What the rotor gives back after a step. Hub loads in shaft axes (x forward, y starboard,
    z down the shaft), the blades' aerodynamic loads on the hub (lbf, lbf.ft)."""

    rpm: float
    thrust_lbf: float  # instantaneous (eq. 9)
    thrust_avg_lbf: float  # last revolution (sec. 2.2.1)
    lift_lbf: float  # seed sec. 2.2.2: T_ave cos(alpha_T)
    drag_lbf: float  # seed sec. 2.2.2: T_ave sin(alpha_T)
    torque_lbft: float
    mu: float
    beta_1_deg: float  # blade 1, instantaneous
    beta_max_deg: float  # last revolution, all blades
    beta_min_deg: float
    hub_fx_lbf: float
    hub_fy_lbf: float
    hub_fz_lbf: float
    hub_mx_lbft: float
    hub_my_lbft: float
    hub_mz_lbft: float
    steady: bool
    diverged: bool
    # the means over the last communication step (what the airframe is given) and the verdict code
    # (rotor_fmu.tsm: 0 running, 1 steady, 2 flap divergence, 3 rotor stall, 4 overspeed)
    thrust_step_lbf: float = math.nan
    hub_fx_step_lbf: float = math.nan
    hub_fy_step_lbf: float = math.nan
    hub_fz_step_lbf: float = math.nan
    hub_mx_step_lbft: float = math.nan
    hub_my_step_lbft: float = math.nan
    hub_mz_step_lbft: float = math.nan
    verdict: int = 0

    @property
    def flapping_deg(self) -> float:
        """The largest |beta| of any blade over the last revolution."""
        return max(abs(self.beta_max_deg), abs(self.beta_min_deg))


class NativeRotor:
    """The TSM engine itself (continuous mode): same inputs and outputs as the FMU.

    ``step`` is :meth:`Simulation.set_case` + :meth:`Simulation.advance`, and the outputs are
    :meth:`Simulation.step_values` and :meth:`Simulation.revolution_values`, as the FMU's (the
    tests check the two backends give the same)."""

    name = "native"

    def __init__(self, cfg=None, hub_motion: bool = True):
        from rotor_fmu.rotor import load_config

        self.cfg = cfg if cfg is not None else load_config()
        self.hub_motion = hub_motion
        self.sim = None
        self.t_s = 0.0

    def _case(self, u: RotorInputs):
        from rotor_fmu.simulation import CaseInputs

        return CaseInputs(
            theta0_deg=u.theta0_deg,
            b1_deg=u.b1_deg,
            alpha_s_deg=u.alpha_s_deg,
            v_fts=u.v_fts,
            a1_deg=u.a1_deg,
            density_slugft3=u.density_slugft3,
            speed_of_sound_fts=u.speed_of_sound_fts,
        )

    def start(self, inputs: RotorInputs) -> None:
        from rotor_fmu.simulation import Simulation

        self.sim = Simulation([self._case(inputs)], self.cfg, continuous=True, hub_motion=self.hub_motion)
        self.t_s = 0.0

    def step(self, inputs: RotorInputs, dt_s: float) -> RotorOutputs:
        from rotor_fmu.simulation import REVOLUTION_KEYS, STEP_KEYS

        sim = self.sim
        try:
            sim.set_case(0, self._case(inputs))
            if self.hub_motion:
                sim.set_hub_rates(0, inputs.p_hub_rad_s, inputs.q_hub_rad_s)
        except RotorFmuError as exc:
            raise FlightError(f"rotor inputs at t = {self.t_s:.3f} s: {exc}") from exc
        self.t_s += dt_s
        sim.advance(self.t_s)
        row = sim.state[0].tolist()
        out = dict(zip(STEP_KEYS, sim.step_values(0, row)))
        out.update(zip(REVOLUTION_KEYS, sim.revolution_values(0, row)))  # lift, drag: seed sec. 2.2.2
        code = sim.progress(0, row)[3]
        status = NAMES[code]
        return RotorOutputs(
            rpm=out["rpm"],
            thrust_lbf=out["thrust_lbf"],
            thrust_avg_lbf=out["thrust_avg_lbf"],
            lift_lbf=out["lift_lbf"],
            drag_lbf=out["drag_lbf"],
            torque_lbft=out["torque_lbft"],
            mu=out["mu"],
            beta_1_deg=out["beta_1_deg"],
            beta_max_deg=out["beta_max_deg"],
            beta_min_deg=out["beta_min_deg"],
            hub_fx_lbf=out["hub_fx_lbf"],
            hub_fy_lbf=out["hub_fy_lbf"],
            hub_fz_lbf=out["hub_fz_lbf"],
            hub_mx_lbft=out["hub_mx_lbft"],
            hub_my_lbft=out["hub_my_lbft"],
            hub_mz_lbft=out["hub_mz_lbft"],
            steady=status == "steady",
            diverged=status in FAILURES,
            thrust_step_lbf=out["thrust_step_lbf"],
            hub_fx_step_lbf=out["hub_fx_step_lbf"],
            hub_fy_step_lbf=out["hub_fy_step_lbf"],
            hub_fz_step_lbf=out["hub_fz_step_lbf"],
            hub_mx_step_lbft=out["hub_mx_step_lbft"],
            hub_my_step_lbft=out["hub_my_step_lbft"],
            hub_mz_step_lbft=out["hub_mz_step_lbft"],
            verdict=code,
        )

    def status(self) -> str:
        return self.sim.status[0] if self.sim is not None else "not started"

    def close(self) -> None:
        self.sim = None


class FmuRotor:
    """The AutorotatingRotor FMU (FMI 2.0 co-simulation) through fmpy's FMU2Slave."""

    name = "fmu"
    # FMU variable -> CaseInputs field / the native backend's output key (rotor_fmu.fmu.variables)
    INPUTS = {**INPUT_FIELDS, **HUB_RATE_FIELDS}
    OUTPUTS = {
        name: OUTPUT_KEYS.get(name, name)
        for name in (
            *("rpm", "thrust", "thrust_avg", "lift", "drag", "torque", "mu"),
            *("beta_1", "beta_max", "beta_min"),
            *("hub_Fx", "hub_Fy", "hub_Fz", "hub_Mx", "hub_My", "hub_Mz"),
            *("steady", "diverged"),
            *("thrust_step", "hub_Fx_step", "hub_Fy_step", "hub_Fz_step"),
            *("hub_Mx_step", "hub_My_step", "hub_Mz_step", "verdict"),
        )
    }

    def __init__(self, fmu_path, logging: bool = False, hub_motion: bool = True):
        self.logging = logging
        self.hub_motion = hub_motion
        try:
            from fmpy import extract, read_model_description
        except ImportError as exc:  # pragma: no cover - fmpy is a dependency of the flight extra
            raise FlightError("the FMU rotor backend needs fmpy (pip install fmpy)") from exc
        self.path = Path(fmu_path)
        if not self.path.is_file():
            raise FlightError(f"FMU {self.path}: no such file (build it with `rotor-fmu build-fmu`)")
        try:
            self.md = read_model_description(str(self.path))
        except Exception as exc:
            raise FlightError(f"FMU {self.path}: cannot read modelDescription.xml ({exc})") from exc
        if self.md.coSimulation is None:
            raise FlightError(f"FMU {self.path}: no co-simulation interface")
        variables = {v.name: v for v in self.md.modelVariables}
        self.variables = variables
        missing = [n for n in (*self.INPUTS, *self.OUTPUTS) if n not in variables]
        if missing:
            raise FlightError(f"FMU {self.path}: missing variable(s) {', '.join(missing)}")
        self.vr_in = [variables[n].valueReference for n in self.INPUTS]
        self.real_out = [n for n in self.OUTPUTS if variables[n].type == "Real"]
        self.bool_out = [n for n in self.OUTPUTS if variables[n].type == "Boolean"]
        self.int_out = [n for n in self.OUTPUTS if variables[n].type == "Integer"]
        self.vr_real = [variables[n].valueReference for n in self.real_out]
        self.vr_bool = [variables[n].valueReference for n in self.bool_out]
        self.vr_int = [variables[n].valueReference for n in self.int_out]
        self._extract = extract
        self.unzipdir = None
        self.fmu = None
        self.t_s = 0.0

    def start(self, inputs: RotorInputs) -> None:
        from fmpy.fmi2 import FMU2Slave

        self.unzipdir = self._extract(str(self.path))
        try:
            self.fmu = FMU2Slave(
                guid=self.md.guid,
                unzipDirectory=self.unzipdir,
                modelIdentifier=self.md.coSimulation.modelIdentifier,
                instanceName="rotor",
            )
            self.fmu.instantiate(loggingOn=self.logging)
            self.fmu.setupExperiment(startTime=0.0)
            # co-simulation mode; blade elements beyond the airfoil table's Mach range clamped to
            # its last Mach, as the native engine does (docs/fmu.md)
            for name, value in (
                ("stop_at_verdict", False),
                ("clamp_mach", True),
                ("hub_motion", self.hub_motion),
            ):
                if name in self.variables:
                    self.fmu.setBoolean([self.variables[name].valueReference], [value])
            self.fmu.enterInitializationMode()
            self._set(inputs)
            self.fmu.exitInitializationMode()
        except Exception as exc:
            raise FlightError(f"FMU {self.path.name}: initialisation failed ({exc})") from exc
        self.t_s = 0.0

    def _set(self, u: RotorInputs) -> None:
        self.fmu.setReal(self.vr_in, [float(getattr(u, attr)) for attr in self.INPUTS.values()])

    def step(self, inputs: RotorInputs, dt_s: float) -> RotorOutputs:
        try:
            self._set(inputs)
            self.fmu.doStep(currentCommunicationPoint=self.t_s, communicationStepSize=dt_s)
            values = dict(zip(self.real_out, self.fmu.getReal(self.vr_real), strict=True))
            if self.vr_bool:
                values.update(zip(self.bool_out, self.fmu.getBoolean(self.vr_bool), strict=True))
            if self.vr_int:
                values.update(zip(self.int_out, self.fmu.getInteger(self.vr_int), strict=True))
        except Exception as exc:
            raise FlightError(f"FMU step at t = {self.t_s:.3f} s failed: {exc}") from exc
        self.t_s += dt_s
        kw = {self.OUTPUTS[k]: v for k, v in values.items()}
        kw["steady"] = bool(kw["steady"])
        kw["diverged"] = bool(kw["diverged"])
        kw["verdict"] = int(kw["verdict"])
        return RotorOutputs(**kw)

    def close(self) -> None:
        if self.fmu is not None:
            # free the instance but keep the shared library loaded: unloading pythonfmu's library
            # from a process that goes on running Python is not safe (as in tests/test_fmu.py)
            try:
                self.fmu.terminate()
            except Exception:  # noqa: BLE001 - the instance may already be in an error state
                pass
            try:
                self.fmu.fmi2FreeInstance(self.fmu.component)
            except Exception:  # noqa: BLE001
                pass
            self.fmu = None
        if self.unzipdir is not None:
            shutil.rmtree(self.unzipdir, ignore_errors=True)
            self.unzipdir = None


# ------------------------------------------------------------------ the mapping (axes and units)


def _shaft_axes(mast_tilt_deg: float):
    """Unit vectors of the shaft axes in body components (x_s, y_s, z_s)."""
    t = mast_tilt_deg * DEG
    c, s = math.cos(t), math.sin(t)
    return (c, 0.0, -s), (0.0, 1.0, 0.0), (s, 0.0, c)


def rotor_inflow(
    u_fps: float, v_fps: float, w_fps: float, mast_tilt_deg: float
) -> tuple[float, float, float]:
    """Airframe velocity relative to the air (body axes, ft/s) -> (V ft/s, alpha_s deg, psi_w deg).

    V is the true airspeed; alpha_s the shaft angle of attack (positive with the air coming up
    through the disc); psi_w the azimuth of the in-plane velocity from the shaft x axis
    (positive towards starboard; zero without sideslip)."""
    ex, _, ez = _shaft_axes(mast_tilt_deg)
    us = u_fps * ex[0] + w_fps * ex[2]
    vs = v_fps
    ws = u_fps * ez[0] + w_fps * ez[2]
    v_inplane = math.hypot(us, vs)
    speed = math.sqrt(us * us + vs * vs + ws * ws)
    alpha_s = math.atan2(ws, v_inplane) / DEG
    psi_w = math.atan2(vs, us) / DEG if v_inplane > 1e-9 else 0.0
    return speed, alpha_s, psi_w


def shaft_to_body(vec_rotor, mast_tilt_deg: float, psi_w_deg: float = 0.0) -> np.ndarray:
    """A rotor vector (force or moment) in the engine's axes -> body axes.

    The engine's axes are the shaft axes turned by psi_w about the shaft z axis (x along the
    in-plane velocity); the shaft axes are the body axes pitched back by the mast tilt."""
    fx, fy, fz = (float(c) for c in vec_rotor)
    p = psi_w_deg * DEG
    xs = fx * math.cos(p) - fy * math.sin(p)
    ys = fx * math.sin(p) + fy * math.cos(p)
    ex, _, ez = _shaft_axes(mast_tilt_deg)
    return np.array([xs * ex[0] + fz * ez[0], ys, xs * ex[2] + fz * ez[2]])


def body_to_wind_lift_drag(force_body, u_fps: float, v_fps: float, w_fps: float) -> tuple[float, float]:
    """(lift, drag) of a body-axis force: drag along minus the velocity, lift perpendicular to it
    in the body x-z plane, positive up."""
    fx, fy, fz = (float(c) for c in force_body)
    speed = math.sqrt(u_fps * u_fps + v_fps * v_fps + w_fps * w_fps)
    if speed < 1e-9:
        return -fz, -fx
    drag = -(fx * u_fps + fy * v_fps + fz * w_fps) / speed
    alpha = math.atan2(w_fps, u_fps)
    lift = fx * math.sin(alpha) - fz * math.cos(alpha)
    return lift, drag


def body_to_rotor(vec_body, mast_tilt_deg: float, psi_w_deg: float = 0.0) -> np.ndarray:
    """A body-axis vector -> the engine's axes: the inverse (transpose) of :func:`shaft_to_body`."""
    bx, by, bz = (float(c) for c in vec_body)
    ex, _, ez = _shaft_axes(mast_tilt_deg)
    xs = bx * ex[0] + bz * ex[2]
    zs = bx * ez[0] + bz * ez[2]
    p = psi_w_deg * DEG
    return np.array([xs * math.cos(p) + by * math.sin(p), -xs * math.sin(p) + by * math.cos(p), zs])


def hub_rates(
    p_rad_s: float,
    q_rad_s: float,
    r_rad_s: float,
    mast_tilt_deg: float,
    tilt_rate_dps: float,
    psi_w_deg: float,
) -> tuple[float, float]:
    """The hub's roll and pitch rates in the engine's axes (rad/s): the body rates (p, q, r)
    turned into shaft axes, plus the mast's tilt rate about the body y axis (a tilt growing
    tilts the disc back: a nose-up rate of the shaft), turned by psi_w. The yaw rate about the
    shaft only shifts the rotor speed relative to the hub (r / Omega < 1 %): not passed."""
    w = body_to_rotor((p_rad_s, q_rad_s + tilt_rate_dps * DEG, r_rad_s), mast_tilt_deg, psi_w_deg)
    return float(w[0]), float(w[1])


def rotor_loads_body(
    out: RotorOutputs, mast_tilt_deg: float, psi_w_deg: float = 0.0, step_mean: bool = False
):
    """Hub force (lbf) and moment (lbf.ft) of a rotor output in body axes: the instantaneous ones,
    or with ``step_mean`` the means over the last communication step."""
    if step_mean:
        f = (out.hub_fx_step_lbf, out.hub_fy_step_lbf, out.hub_fz_step_lbf)
        m = (out.hub_mx_step_lbft, out.hub_my_step_lbft, out.hub_mz_step_lbft)
    else:
        f = (out.hub_fx_lbf, out.hub_fy_lbf, out.hub_fz_lbf)
        m = (out.hub_mx_lbft, out.hub_my_lbft, out.hub_mz_lbft)
    return shaft_to_body(f, mast_tilt_deg, psi_w_deg), shaft_to_body(m, mast_tilt_deg, psi_w_deg)


# ------------------------------------------------------------------ the airframe (JSBSim)


class Airframe:
    """The JSBSim compound gyroplane: load, initialise, read the state, apply the rotor loads, step."""

    def __init__(self, dt_s: float = 0.005, root=None, script=None):
        """The aircraft (by name from ``root``/aircraft), or a JSBSim ``script`` (a path) with the
        aircraft and initial conditions it names; the script's dt then replaces ``dt_s``."""
        try:
            import jsbsim
        except ImportError as exc:  # pragma: no cover
            raise FlightError("the flight needs JSBSim (pip install jsbsim)") from exc
        self.root = Path(root) if root is not None else AIRCRAFT_ROOT
        jsbsim.FGJSBBase().debug_lvl = 0  # no start-up banner and echo of the files
        self.fdm = jsbsim.FGFDMExec(str(self.root), None)
        self.fdm.set_debug_level(0)
        self.script = None if script is None else Path(script).resolve()
        if self.script is not None:
            if not self.script.is_file():
                raise FlightError(f"JSBSim script {script}: no such file")
            try:
                ok = self.fdm.load_script(str(self.script))
            except Exception as exc:
                raise FlightError(f"JSBSim could not load the script {script}: {exc}") from exc
            if not ok:
                raise FlightError(f"JSBSim could not load the script {script}")
            if not self.fdm.run_ic():
                raise FlightError(f"JSBSim rejected the initial conditions of {script}")
            self.dt_s = self.fdm.get_delta_t()
            return
        try:
            ok = self.fdm.load_model(AIRCRAFT_NAME)
        except Exception as exc:
            raise FlightError(
                f"JSBSim could not load {AIRCRAFT_NAME} from {self.root / 'aircraft'}: {exc}"
            ) from exc
        if not ok:
            raise FlightError(f"JSBSim could not load {AIRCRAFT_NAME} from {self.root / 'aircraft'}")
        self.fdm.set_dt(dt_s)
        self.dt_s = dt_s

    def set_level(self, altitude_ft: float, airspeed_fts: float, alpha_deg: float = 0.0) -> None:
        """Initial conditions: level flight (pitch = alpha), wings level, heading north, no rates."""
        fdm = self.fdm
        a = alpha_deg * DEG
        for k, v in (
            ("ic/h-sl-ft", altitude_ft),
            ("ic/psi-true-deg", 0.0),
            ("ic/phi-deg", 0.0),
            ("ic/theta-deg", alpha_deg),
            ("ic/u-fps", airspeed_fts * math.cos(a)),
            ("ic/v-fps", 0.0),
            ("ic/w-fps", airspeed_fts * math.sin(a)),
            ("ic/p-rad_sec", 0.0),
            ("ic/q-rad_sec", 0.0),
            ("ic/r-rad_sec", 0.0),
        ):
            fdm[k] = v
        if not fdm.run_ic():
            raise FlightError("JSBSim rejected the initial conditions")

    def trim(self, mode: int = 0) -> None:
        """JSBSim's trim (``simulation/do_simple_trim``: 0 longitudinal, 1 full) with the rotor
        loads as they are set: FlightError when it does not converge."""
        try:
            self.fdm["simulation/do_simple_trim"] = mode
        except Exception as exc:  # JSBSim raises TrimFailureError
            raise FlightError(f"JSBSim's trim did not converge: {exc}") from exc

    def __getitem__(self, name):
        return self.fdm.get_property_value(name)

    def __setitem__(self, name, value):
        self.fdm.set_property_value(name, float(value))

    def initialise(
        self,
        altitude_ft: float,
        airspeed_fts: float,
        pitch_deg: float = 0.0,
        controls: dict | None = None,
        loads=None,
        settle_s: float = 0.0,
        throttle: float | None = None,
        fuel_freeze: bool = False,
    ) -> None:
        """Level flight, wings level, heading north, at the given true airspeed; engines running,
        the fuel burning (``fuel_freeze``: held, the weight stays what it is).

        JSBSim starts a turboprop at full N1 and its propeller far above the governed speed;
        ``settle_s`` > 0 runs the engines and the governor that long with the aircraft put back
        at the initial conditions every 0.5 s (rotor ``loads`` held), then sets N1 to the
        throttle's value, so that the flight starts with the propellers on speed."""
        fdm = self.fdm
        a = pitch_deg * DEG
        ics = {
            "ic/h-sl-ft": altitude_ft,
            "ic/psi-true-deg": 0.0,
            "ic/phi-deg": 0.0,
            "ic/theta-deg": pitch_deg,
            "ic/u-fps": airspeed_fts * math.cos(a),
            "ic/v-fps": 0.0,
            "ic/w-fps": airspeed_fts * math.sin(a),
            "ic/p-rad_sec": 0.0,
            "ic/q-rad_sec": 0.0,
            "ic/r-rad_sec": 0.0,
        }
        controls = dict(controls or {})

        def reset():
            for k, v in ics.items():
                fdm[k] = v
            for k, v in controls.items():
                fdm[k] = v
            if not fdm.run_ic():
                raise FlightError("JSBSim rejected the initial conditions")
            for k, v in controls.items():
                fdm[k] = v

        reset()
        fdm["propulsion/set-running"] = -1
        fdm["propulsion/fuel_freeze"] = 1 if fuel_freeze else 0
        for i in range(2):
            fdm[f"propulsion/engine[{i}]/constant-speed-mode"] = 0  # the FCS governor sets the pitch
        if loads is not None:
            self.set_rotor_loads(*loads)
        # the aircraft is put back at the initial conditions before every step; the turboprop
        # model drops N1 to idle on the first step after each reset, so N1 is set after it
        n1 = None if throttle is None else 60.0 + 40.0 * min(max(throttle, 0.0), 1.0)
        for _ in range(max(1, int(round(settle_s / self.dt_s)))):
            reset()
            fdm.run()
            if n1 is not None:
                for i in range(2):
                    fdm[f"propulsion/engine[{i}]/n1"] = n1
        fdm.set_sim_time(0.0)  # the flight's clock starts here

    LOAD_PROPERTIES = (
        "external_reactions/rotor-x/magnitude",
        "external_reactions/rotor-y/magnitude",
        "external_reactions/rotor-z/magnitude",
        "external_reactions/rotor-l/magnitude-lbsft",
        "external_reactions/rotor-m/magnitude-lbsft",
        "external_reactions/rotor-n/magnitude-lbsft",
    )

    def set_rotor_loads(self, force_body, moment_body) -> None:
        """Hub force (lbf) and moment (lbf.ft) in body axes: the magnitudes of the fixed-direction
        external reactions of the aircraft file (force at the hub, pure moment)."""
        if not hasattr(self, "_load_nodes"):
            pm = self.fdm.get_property_manager()
            self._load_nodes = [pm.get_node(p) for p in self.LOAD_PROPERTIES]
        values = (force_body[0], force_body[1], force_body[2], moment_body[0], moment_body[1], moment_body[2])
        for node, value in zip(self._load_nodes, values, strict=True):
            node.set_double_value(float(value))

    def advance(self, dt_s: float, script: bool = False) -> bool:
        """Run JSBSim for dt_s (its own steps). Returns False when a script has ended (``script``:
        JSBSim's run() returning false is then the script's end, not a failure)."""
        n = max(1, int(round(dt_s / self.dt_s)))
        for _ in range(n):
            try:
                ok = self.fdm.run()
            except Exception as exc:
                raise FlightError(
                    f"JSBSim step at t = {self.fdm.get_sim_time():.3f} s failed: {exc}"
                ) from exc
            if not ok:
                if script:
                    return False
                raise FlightError(f"JSBSim stopped at t = {self.fdm.get_sim_time():.3f} s")
        self.check_state()
        return True

    # the rotor in the property tree (declared in the aircraft file): property -> RotorOutputs field
    ROTOR_OUTPUT_PROPERTIES = {
        "rotor/rpm": "rpm",
        "rotor/mu": "mu",
        "rotor/thrust-lbs": "thrust_step_lbf",
        "rotor/thrust-avg-lbs": "thrust_avg_lbf",
        "rotor/lift-lbs": "lift_lbf",
        "rotor/drag-lbs": "drag_lbf",
        "rotor/torque-lbsft": "torque_lbft",
        "rotor/beta-1-deg": "beta_1_deg",
        "rotor/beta-max-deg": "beta_max_deg",
        "rotor/beta-min-deg": "beta_min_deg",
        "rotor/flapping-deg": "flapping_deg",
        "rotor/verdict": "verdict",
        "rotor/steady": "steady",
        "rotor/diverged": "diverged",
        "rotor/hub-fx-lbs": "hub_fx_step_lbf",
        "rotor/hub-fy-lbs": "hub_fy_step_lbf",
        "rotor/hub-fz-lbs": "hub_fz_step_lbf",
        "rotor/hub-mx-lbsft": "hub_mx_step_lbft",
        "rotor/hub-my-lbsft": "hub_my_step_lbft",
    }
    ROTOR_INPUT_PROPERTIES = {
        "rotor/theta0-deg": "theta0_deg",
        "rotor/b1-deg": "b1_deg",
        "rotor/a1-deg": "a1_deg",
        "rotor/alpha-s-deg": "alpha_s_deg",
        "rotor/v-fps": "v_fts",
        "rotor/p-hub-rad_sec": "p_hub_rad_s",
        "rotor/q-hub-rad_sec": "q_hub_rad_s",
    }

    def set_rotor_properties(self, out: RotorOutputs, inputs: RotorInputs, psi_w_deg: float) -> None:
        """The rotor's inputs and outputs of this step into the property tree (rotor/...; hub loads
        in the engine's axes, means over the step)."""
        if not hasattr(self, "_rotor_nodes"):
            pm = self.fdm.get_property_manager()
            self._rotor_nodes = (
                [(pm.get_node(k), f) for k, f in self.ROTOR_OUTPUT_PROPERTIES.items()],
                [(pm.get_node(k), f) for k, f in self.ROTOR_INPUT_PROPERTIES.items()],
                pm.get_node("rotor/psi-w-deg"),
            )
        outs, ins, psi_node = self._rotor_nodes
        for node, f in outs:
            node.set_double_value(float(getattr(out, f)))
        for node, f in ins:
            node.set_double_value(float(getattr(inputs, f)))
        psi_node.set_double_value(float(psi_w_deg))

    def check_state(self) -> None:
        for name in ("velocities/vt-fps", "position/h-sl-ft", "attitude/theta-rad", "attitude/phi-rad"):
            v = self.fdm[name]
            if not math.isfinite(v):
                raise FlightError(f"JSBSim state {name} = {v} at t = {self.fdm.get_sim_time():.3f} s")
        if self.fdm["position/h-agl-ft"] < 5.0:
            raise FlightError(f"the aircraft hit the ground at t = {self.fdm.get_sim_time():.3f} s")

    # the airframe state the loop reads every step: name in the state dict -> JSBSim property
    STATE_PROPERTIES = {
        "u_fps": "velocities/u-aero-fps",
        "v_fps": "velocities/v-aero-fps",
        "w_fps": "velocities/w-aero-fps",
        "airspeed_fts": "velocities/vt-fps",
        "altitude_ft": "position/h-sl-ft",
        "climb_rate_fts": "velocities/h-dot-fps",
        "alpha_deg": "aero/alpha-deg",
        "beta_deg": "aero/beta-deg",
        "theta_deg": "attitude/theta-deg",
        "phi_deg": "attitude/phi-deg",
        "psi_deg": "attitude/psi-deg",
        "p_rad_s": "velocities/p-rad_sec",
        "q_rad_s": "velocities/q-rad_sec",
        "r_rad_s": "velocities/r-rad_sec",
        "udot_fts2": "accelerations/udot-ft_sec2",
        "density_slugft3": "atmosphere/rho-slugs_ft3",
        "speed_of_sound_fts": "atmosphere/a-fps",
        "mast_tilt_deg": "fcs/mast-tilt-deg",
        "theta0_deg": "fcs/theta0-deg",
        "b1_deg": "fcs/b1-deg",
        "a1_deg": "fcs/a1-deg",
        "throttle": "fcs/throttle-pos-norm",
        "elevator": "fcs/elevator-pos-norm",
        "flaperon": "fcs/flaperon-pos-norm",
        "rudder": "fcs/rudder-pos-norm",
        "prop_rpm": "propulsion/engine[0]/propeller-rpm",
        "blade_angle_deg": "propulsion/engine[0]/blade-angle",
        "thrust0_lbf": "propulsion/engine[0]/thrust-lbs",
        "thrust1_lbf": "propulsion/engine[1]/thrust-lbs",
        "power0_hp": "propulsion/engine[0]/power-hp",
        "power1_hp": "propulsion/engine[1]/power-hp",
        "weight_lbf": "inertia/weight-lbs",
        "ixx_slugft2": "inertia/ixx-slugs_ft2",
        "iyy_slugft2": "inertia/iyy-slugs_ft2",
        "izz_slugft2": "inertia/izz-slugs_ft2",
        "wing_area_ft2": "metrics/Sw-sqft",
        "rotor_lift_cmd_lbf": "ap/rotor-lift-cmd-lbs",
        # the commands of a JSBSim script (FlightControllers with schedule=None)
        "airspeed_cmd_fts": "ap/airspeed-cmd-fps",
        "altitude_cmd_ft": "ap/altitude-cmd-ft",
        "alpha_s_cmd_deg": "ap/alpha-s-cmd-deg",
        "theta0_cmd_deg": "fcs/theta0-cmd-deg",
        "b1_cmd_deg": "fcs/b1-cmd-deg",
    }

    def _nodes(self):
        if not hasattr(self, "_state_nodes"):
            pm = self.fdm.get_property_manager()
            self._state_nodes = [(k, pm.get_node(p)) for k, p in self.STATE_PROPERTIES.items()]
        return self._state_nodes

    def state(self) -> dict:
        """The airframe state (units in the names), read through cached property nodes."""
        d = {k: n.get_double_value() for k, n in self._nodes()}
        d["t_s"] = self.fdm.get_sim_time()
        d["thrust_lbf"] = d.pop("thrust0_lbf") + d.pop("thrust1_lbf")
        d["power_hp"] = d.pop("power0_hp") + d.pop("power1_hp")
        return d


def rotor_inputs_from_state(state: dict, tilt_rate_dps: float = 0.0) -> tuple[RotorInputs, float]:
    """Airframe state (incl. the FCS positions of the rotor controls) -> rotor inputs, psi_w."""
    tilt = state["mast_tilt_deg"]
    v, alpha_s, psi_w = rotor_inflow(state["u_fps"], state["v_fps"], state["w_fps"], tilt)
    p_hub, q_hub = hub_rates(state["p_rad_s"], state["q_rad_s"], state["r_rad_s"], tilt, tilt_rate_dps, psi_w)
    return RotorInputs(
        theta0_deg=state["theta0_deg"],
        b1_deg=state["b1_deg"],
        a1_deg=state["a1_deg"],
        alpha_s_deg=alpha_s,
        v_fts=v,
        density_slugft3=state["density_slugft3"],
        speed_of_sound_fts=state["speed_of_sound_fts"],
        p_hub_rad_s=p_hub,
        q_hub_rad_s=q_hub,
    ), psi_w


# ------------------------------------------------------------------ the loop


@dataclass
class StepRecord:
    """One communication step, as written to flight.csv (see integration/fly.py for the columns)."""

    state: dict
    rotor_in: RotorInputs
    rotor_out: RotorOutputs
    force_body: np.ndarray
    moment_body: np.ndarray
    psi_w_deg: float

    def row(self) -> dict:
        s = self.state
        lift_w, drag_w = body_to_wind_lift_drag(self.force_body, s["u_fps"], s["v_fps"], s["w_fps"])
        o = self.rotor_out
        r = {
            "rpm": o.rpm,
            "lift_lbf": o.lift_lbf,
            "drag_lbf": o.drag_lbf,
            "beta_1_deg": o.beta_1_deg,
            "diverged": o.diverged,
            "steady": o.steady,
            "mu": o.mu,
            "torque_lbft": o.torque_lbft,
            "thrust_avg_lbf": o.thrust_avg_lbf,
        }
        return {
            "time_s": s["t_s"],
            "airspeed_fts": s["airspeed_fts"],
            "altitude_ft": s["altitude_ft"],
            "rpm": r["rpm"],
            "theta0_deg": self.rotor_in.theta0_deg,
            "B1_deg": self.rotor_in.b1_deg,
            "A1_deg": self.rotor_in.a1_deg,
            "alpha_s_deg": self.rotor_in.alpha_s_deg,
            "rotor_lift_lbf": r["lift_lbf"],
            "rotor_drag_lbf": r["drag_lbf"],
            "rotor_lift_wind_lbf": lift_w,
            "rotor_drag_wind_lbf": drag_w,
            "flapping_deg": self.rotor_out.flapping_deg,
            "beta_1_deg": r["beta_1_deg"],
            "throttle": s["throttle"],
            "elevator": s["elevator"],
            "flaperon": s["flaperon"],
            "rudder": s["rudder"],
            "diverged": int(r["diverged"]),
            "steady": int(r["steady"]),
            "mast_tilt_deg": s["mast_tilt_deg"],
            "alpha_deg": s["alpha_deg"],
            "beta_deg": s["beta_deg"],
            "theta_deg": s["theta_deg"],
            "phi_deg": s["phi_deg"],
            "climb_rate_fts": s["climb_rate_fts"],
            "mu": r["mu"],
            "torque_lbft": r["torque_lbft"],
            "thrust_avg_lbf": r["thrust_avg_lbf"],
            "hub_fx_body_lbf": float(self.force_body[0]),
            "hub_fy_body_lbf": float(self.force_body[1]),
            "hub_fz_body_lbf": float(self.force_body[2]),
            "hub_mx_body_lbft": float(self.moment_body[0]),
            "hub_my_body_lbft": float(self.moment_body[1]),
            "hub_mz_body_lbft": float(self.moment_body[2]),
            "prop_thrust_lbf": s["thrust_lbf"],
            "shaft_power_hp": s["power_hp"],
            "prop_rpm": s["prop_rpm"],
            "blade_angle_deg": s["blade_angle_deg"],
            "density_slugft3": s["density_slugft3"],
        }


class CoSimulation:
    """JSBSim airframe + rotor backend at a fixed communication step.

    ``controller(state, rotor_out) -> dict`` of FCS command properties is called at the start of
    each step (``rotor_out`` of the previous step, None at the first); ``controller=None`` leaves
    the FCS to what sets it (a JSBSim script's events, a pilot). The airframe is given the rotor's
    hub loads averaged over the step (``step_mean``; False: the instantaneous loads at the step's
    end, held, which alias the b/rev loads), and the rotor the hub's rates (body rates and the
    mast's tilt rate, from the tilt's change over the last step)."""

    def __init__(
        self, airframe: Airframe, rotor, controller=None, step_s: float = 0.01, step_mean: bool = True
    ):
        if not step_s > 0:
            raise FlightError(f"communication step = {step_s}: expected > 0 s")
        n_jsb = step_s / airframe.dt_s
        if abs(n_jsb - round(n_jsb)) > 1e-6:
            raise FlightError(
                f"communication step {step_s} s is not a multiple of the JSBSim step {airframe.dt_s} s"
            )
        self.airframe = airframe
        self.rotor = rotor
        self.controller = controller
        self.step_s = step_s
        self.step_mean = step_mean
        self.last_out: RotorOutputs | None = None
        self.script = False  # a JSBSim script drives the FCS: its end ends the flight
        self.ended = False
        self._tilt_prev: float | None = None

    def step(self) -> StepRecord:
        af = self.airframe
        state = af.state()
        if self.controller is not None:
            for prop, value in self.controller(state, self.last_out).items():
                af[prop] = value
        tilt = state["mast_tilt_deg"]
        tilt_rate = 0.0 if self._tilt_prev is None else (tilt - self._tilt_prev) / self.step_s
        self._tilt_prev = tilt
        rotor_in, psi_w = rotor_inputs_from_state(state, tilt_rate)
        try:
            out = self.rotor.step(rotor_in, self.step_s)
        except FlightError:
            raise
        except Exception as exc:  # noqa: BLE001 - any failure of the rotor stops the flight
            raise FlightError(f"rotor step at t = {state['t_s']:.3f} s failed: {exc}") from exc
        for name in ("rpm", "hub_fx_lbf", "hub_fz_lbf", "hub_my_lbft", "hub_fz_step_lbf"):
            if not math.isfinite(getattr(out, name)):
                raise FlightError(f"rotor output {name} = {getattr(out, name)} at t = {state['t_s']:.3f} s")
        force, moment = rotor_loads_body(out, tilt, psi_w, step_mean=self.step_mean)
        af.set_rotor_loads(force, moment)
        af.set_rotor_properties(out, rotor_in, psi_w)
        self.ended = not af.advance(self.step_s, script=self.script)
        self.last_out = out
        return StepRecord(
            state=state,
            rotor_in=rotor_in,
            rotor_out=out,
            force_body=force,
            moment_body=moment,
            psi_w_deg=psi_w,
        )
