"""``rotor-fmu fly``: the compound gyroplane flown in JSBSim with the rotor coupled.

>>> from integration.fly import fly, fly_script
>>> result = fly("adverse", duration_s=20.0, out_dir="out/flight", rotor_backend="native")  # doctest: +SKIP
>>> result = fly_script("integration/scripts/adverse.xml", out_dir="out/s")                # doctest: +SKIP

Two ways to give the flight:

* a **JSBSim script** (:func:`fly_script`, ``rotor-fmu fly --script FILE.xml``): the script's
  initial conditions, its events setting the rotor settings (``fcs/theta0-cmd-deg``,
  ``fcs/b1-cmd-deg``, ``ap/alpha-s-cmd-deg``) and the loops' commands (``ap/airspeed-cmd-fps``,
  ``ap/altitude-cmd-ft``), its end time. The shipped scripts (``integration/scripts/``) are the
  adverse and the fixed acceleration; ``--schedule adverse|fixed`` is their shorthand.
* a **schedule** (:func:`fly`, ``--schedule FILE.csv``): the rotor settings interpolated at the
  measured airspeed along a speed profile (hold, constant acceleration, hold).

Both start with the **coupled trim** (:func:`coupled_trim`): the rotor alone from 470 rpm to
autorotation at the start's settings (the TSM's transient), then JSBSim's trim with the rotor's
loads averaged over whole revolutions, and the rotor's collective and lateral cyclic corrected
until the rotor carries the airframe's weight without a rolling moment and both agree. The
engines then settle (JSBSim starts a turboprop at full N1 with its propeller far above the
governed speed) and the flight's clock starts. The rotor is the moving-hub form (body rates
and the mast's tilt rate act on it) and the airframe holds the rotor's loads averaged over
each communication step.

Written to ``out_dir``: ``flight.csv`` (one row every communication step, 0.02 s by default;
columns below), ``flight.png`` and ``flight_summary.json``. Rows are flushed as the flight goes,
so a failure (an FMU or JSBSim error) leaves the history up to that point; the error is raised
afterwards as :class:`~integration.harness.FlightError`.

Outcomes: ``completed`` (the end reached; the summary says whether the goal was met),
``rotor_diverged`` (flap divergence beyond the hard limit, rotor stall or overspeed: the flight
stops there) or ``altitude_lost`` (more than ``altitude_abort_ft`` off the reference). The last
two are results, not errors (the fixed schedule is expected to end so).
"""

from __future__ import annotations

import csv
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from rotor_fmu.errors import InputError
from rotor_fmu.units import DEG

from .controllers import (
    LIFT_PER_THETA0_LBF_DEG,
    ROLL_PER_A1_LBFT_DEG,
    SENS_V_FTS,
    FlightControllers,
    SpeedProfile,
    Trim,
)
from .harness import (
    AIRCRAFT_ROOT,
    Airframe,
    CoSimulation,
    FlightError,
    FmuRotor,
    NativeRotor,
    RotorInputs,
    shaft_to_body,
)
from .schedule import SCHEDULE_NAMES, load_schedule

REQUIRED_COLUMNS = (
    "time_s",
    "airspeed_fts",
    "altitude_ft",
    "rpm",
    "theta0_deg",
    "B1_deg",
    "alpha_s_deg",
    "rotor_lift_lbf",
    "rotor_drag_lbf",
    "flapping_deg",
    "throttle",
    "elevator",
    "diverged",
)
BACKENDS = ("auto", "fmu", "native")
FMU_NAME = "AutorotatingRotor.fmu"
SCRIPTS_DIR = AIRCRAFT_ROOT / "scripts"


def shipped_script(name: str) -> Path:
    """The shipped JSBSim script of a schedule name (adverse, fixed)."""
    if name not in SCHEDULE_NAMES:
        raise InputError(f"schedule = {name!r}: allowed: {', '.join(SCHEDULE_NAMES)} or a schedule .csv file")
    return SCRIPTS_DIR / f"{name}.xml"


@dataclass
class FlightResult:
    outcome: str
    message: str
    csv_path: Path
    plot_paths: list = field(default_factory=list)
    summary: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    @property
    def goal_met(self) -> bool:
        return bool(self.summary.get("goal_met"))


# ------------------------------------------------------------------ the rotor backend


def find_or_build_fmu(out_dir: Path, fmu_path=None, rotor_cfg=None) -> Path:
    """An explicit FMU path, else a fresh ``out_dir/AutorotatingRotor.fmu`` built from this
    checkout for ``rotor_cfg`` (default: the seed's rotor; ``rotor_fmu.fmu.build.build_fmu``,
    under a second), so the FMU flown is never a stale one."""
    if fmu_path is not None:
        p = Path(fmu_path)
        if not p.is_file():
            raise FlightError(f"FMU {p}: no such file")
        return p
    try:
        from rotor_fmu.fmu.build import build_fmu
    except ImportError as exc:
        raise FlightError(
            "the FMU builder (rotor_fmu.fmu.build) is not available; use --rotor-backend native"
        ) from exc
    try:
        return Path(build_fmu(Path(out_dir), cfg=rotor_cfg))
    except Exception as exc:  # noqa: BLE001 - reported, and auto falls back
        raise FlightError(f"building the FMU failed: {exc}") from exc


def make_backend(name, out_dir: Path, fmu_path=None, rotor_cfg=None, hub_motion: bool = True):
    """(backend, notes). ``auto`` prefers the FMU and falls back to the native engine; both fly
    ``rotor_cfg`` (default: the seed's rotor). An object with ``start``, ``step`` and ``close``
    (a backend) is used as it is."""
    if all(hasattr(name, m) for m in ("start", "step", "close")):
        return name, []
    if name not in BACKENDS:
        raise InputError(f"rotor backend = {name!r}: allowed: {', '.join(BACKENDS)}")
    if name == "native":
        return NativeRotor(rotor_cfg, hub_motion=hub_motion), []
    if fmu_path is not None and rotor_cfg is not None:
        raise InputError("give either an FMU file or a rotor config, not both (the FMU holds its rotor)")
    try:
        return FmuRotor(find_or_build_fmu(out_dir, fmu_path, rotor_cfg), hub_motion=hub_motion), []
    except FlightError as exc:
        if name == "fmu":
            raise
        native = NativeRotor(rotor_cfg, hub_motion=hub_motion)
        return native, [f"FMU backend unavailable ({exc}); flying the native engine instead"]


# ------------------------------------------------------------------ the coupled trim


def revolution_mean_loads(rotor, inputs: RotorInputs, settle_s: float, revolutions: int = 5, start=False):
    """Run the rotor alone at fixed inputs for ``settle_s`` (from 470 rpm when ``start``: the
    TSM transient), then one communication step of ``revolutions`` whole revolutions at the
    rotor's speed: its step-averaged hub loads are the revolution average. Returns (force,
    moment) in the rotor's axes and the last output (None, None, out if the rotor diverged)."""
    if start:
        rotor.start(inputs)
    out = None
    t = 0.0
    while t < settle_s - 1e-9:
        h = min(0.1, settle_s - t)
        out = rotor.step(inputs, h)
        t += h
        if out.diverged:
            return None, None, out
    rpm = out.rpm if out is not None else 470.0
    out = rotor.step(inputs, revolutions * 60.0 / rpm)
    if out.diverged:
        return None, None, out
    force = np.array([out.hub_fx_step_lbf, out.hub_fy_step_lbf, out.hub_fz_step_lbf])
    moment = np.array([out.hub_mx_step_lbft, out.hub_my_step_lbft, out.hub_mz_step_lbft])
    return force, moment, out


@dataclass
class CoupledTrim:
    """The coupled trim's result: rotor settings, JSBSim's trim and the loads both agree on."""

    theta0_deg: float
    b1_deg: float
    a1_deg: float
    alpha_s_deg: float
    alpha_deg: float  # the fuselage's (= pitch attitude, level flight)
    mast_tilt_deg: float
    pitch_trim_norm: float
    throttle: float
    force_body_lbf: np.ndarray
    moment_body_lbft: np.ndarray
    iterations: int
    last_out: object = None


def coupled_trim(
    rotor,
    airframe: Airframe,
    v_fts: float,
    altitude_ft: float,
    alpha_s_deg: float,
    b1_deg: float,
    theta0_deg: float,
    a1_deg: float = 0.0,
    preroll_s: float = 30.0,
    max_iterations: int = 12,
    tol_deg: float = 0.01,
    rotor_lift_lbf: float | None = None,
) -> CoupledTrim:
    """JSBSim's longitudinal trim iterated with the rotor's revolution-averaged loads, the rotor
    at the shaft angle ``alpha_s_deg`` (the mast tilt follows the fuselage's alpha).

    The rotor runs alone for ``preroll_s`` from 470 rpm (the TSM transient) at the given settings,
    and once more at alpha_s + 0.5 deg: its lift slope dL/dalpha_s. Then, until the corrections
    fall below ``tol_deg``:

    1. the mast tilt that gives alpha_s at the current fuselage alpha; the rotor's mean loads
       turned into body axes with it and held, plus the rotor's lift slope about the current
       alpha (``external_reactions/rotor-trim-lift``: without it the wingless airframe has almost
       no lift slope and the trim no solution), while JSBSim trims throttle, pitch trim, alpha;
    2. the collective corrected by the lift the slope stood for (dL/dalpha_s times the change of
       alpha, over the lift per degree of collective), so that the rotor at alpha_s gives it; or,
       with ``rotor_lift_lbf`` (an airframe with a wing, whose lift slope makes the trim
       well posed: no slope term then), by the rotor's lift (seed sec. 2.2.2) short of that
       target, the wing carrying the rest; the lateral cyclic by JSBSim's remaining rolling
       moment over the rolling moment per degree;
    3. the rotor runs on (4 s) at the new settings to its autorotation and averages again.

    At the end the rotor at alpha_s and the airframe at the trimmed alpha agree: the loads JSBSim
    trimmed with are the rotor's (to the tolerance), and the slope term is set back to zero."""
    fdm = airframe.fdm
    rho, a_sound = airframe["atmosphere/rho-slugs_ft3"], airframe["atmosphere/a-fps"]
    k_lift = float(np.interp(v_fts, SENS_V_FTS, LIFT_PER_THETA0_LBF_DEG))
    k_roll = float(np.interp(v_fts, SENS_V_FTS, ROLL_PER_A1_LBFT_DEG))

    def loads(theta0, a1, alpha_s, settle, start=False):
        inputs = RotorInputs(theta0, b1_deg, a1, alpha_s, v_fts, rho, a_sound)
        f, m, out = revolution_mean_loads(rotor, inputs, settle, start=start)
        if f is None:
            raise FlightError(
                f"the rotor left autorotation in the coupled trim at V = {v_fts:g} ft/s (alpha_s "
                f"{alpha_s:.2f}, B1 {b1_deg:.2f}, theta0 {theta0:.2f}, A1 {a1:.2f} deg)"
            )
        return f, m, out

    theta0, a1, alpha = theta0_deg, a1_deg, 0.0
    f, m, out = loads(theta0, a1, alpha_s_deg, preroll_s, start=True)
    f2, _, _ = loads(theta0, a1, alpha_s_deg + 0.5, 4.0)
    lift_slope = -(f2[2] - f[2]) / (0.5 * DEG)  # lbf/rad, along -z of the shaft (thrust)
    f, m, out = loads(theta0, a1, alpha_s_deg, 4.0)
    fb = mb = None
    for iteration in range(1, max_iterations + 1):  # noqa: B007 - reported after the loop
        tilt = alpha_s_deg - alpha
        fb, mb = shaft_to_body(f, tilt), shaft_to_body(m, tilt)
        airframe.set_level(altitude_ft, v_fts, alpha)
        for prop, value in (
            ("fcs/mast-tilt-cmd-deg", tilt),
            ("fcs/theta0-cmd-deg", theta0),
            ("fcs/b1-cmd-deg", b1_deg),
            ("fcs/a1-cmd-deg", a1),
            ("rotor/trim-lift-slope-lbs_rad", lift_slope if rotor_lift_lbf is None else 0.0),
            ("rotor/trim-alpha0-rad", alpha * DEG),
        ):
            fdm[prop] = value
        airframe.set_rotor_loads(fb, mb)
        try:
            airframe.trim(0)
        finally:
            fdm["rotor/trim-lift-slope-lbs_rad"] = 0.0
        new_alpha = fdm["aero/alpha-deg"]
        if rotor_lift_lbf is None:
            d_theta0 = lift_slope * (new_alpha - alpha) * DEG / k_lift
        else:
            d_theta0 = (rotor_lift_lbf - out.lift_lbf) / k_lift
        d_a1 = -fdm["moments/l-total-lbsft"] / k_roll
        d_alpha, alpha = new_alpha - alpha, new_alpha
        if max(abs(d_theta0), abs(d_a1), abs(d_alpha)) < tol_deg:
            break
        theta0 += float(np.clip(d_theta0, -3.0, 3.0))
        a1 = float(np.clip(a1 + d_a1, -8.0, 8.0))
        f, m, out = loads(theta0, a1, alpha_s_deg, 4.0)
    else:
        raise FlightError(
            f"the coupled trim at V = {v_fts:g} ft/s did not converge in {max_iterations} iterations "
            f"(last corrections: theta0 {d_theta0:+.3f}, A1 {d_a1:+.3f}, alpha {d_alpha:+.3f} deg)"
        )
    return CoupledTrim(
        theta0_deg=theta0,
        b1_deg=b1_deg,
        a1_deg=a1,
        alpha_s_deg=alpha_s_deg,
        alpha_deg=alpha,
        mast_tilt_deg=alpha_s_deg - alpha,
        pitch_trim_norm=fdm["fcs/pitch-trim-cmd-norm"],
        throttle=fdm["fcs/throttle-cmd-norm[0]"],
        force_body_lbf=fb,
        moment_body_lbft=mb,
        iterations=iteration,
        last_out=out,
    )


def start_flight(
    airframe: Airframe, trim: CoupledTrim, altitude_ft: float, v_fts: float, settle_s: float = 4.0
):
    """Put the airframe at the trim (controls, loads, pitch trim) and let the engines settle."""
    controls = {
        "fcs/mast-tilt-cmd-deg": trim.mast_tilt_deg,
        "fcs/theta0-cmd-deg": trim.theta0_deg,
        "fcs/b1-cmd-deg": trim.b1_deg,
        "fcs/a1-cmd-deg": trim.a1_deg,
        "fcs/throttle-cmd-norm[0]": trim.throttle,
        "fcs/throttle-cmd-norm[1]": trim.throttle,
        "fcs/pitch-trim-cmd-norm": trim.pitch_trim_norm,
        "fcs/elevator-cmd-norm": 0.0,
    }
    airframe.initialise(
        altitude_ft,
        v_fts,
        pitch_deg=trim.alpha_deg,
        controls=controls,
        loads=(trim.force_body_lbf, trim.moment_body_lbft),
        settle_s=settle_s,
        throttle=trim.throttle,
    )


# ------------------------------------------------------------------ recording and statistics


class FlightRecorder:
    """flight.csv: one row per communication step (the columns of StepRecord.row and the
    controllers' log), flushed every 100 rows and at the end."""

    def __init__(self, csv_path: Path):
        self.path = Path(csv_path)
        self.fh = self.path.open("w", newline="")
        self.writer = None
        self.rows = 0

    def write(self, rec, t_s: float, log: dict) -> None:
        row = rec.row()
        row["time_s"] = t_s
        row.update({f"cmd_{key}": val for key, val in log.items()})
        if self.writer is None:
            self.writer = csv.DictWriter(self.fh, fieldnames=list(row))
            self.writer.writeheader()
        self.writer.writerow(row)
        self.rows += 1
        if self.rows % 100 == 0:
            self.fh.flush()

    def close(self) -> None:
        self.fh.flush()
        self.fh.close()


@dataclass
class FlightStats:
    """Running statistics of a flight, updated every communication step."""

    altitude_ref_ft: float
    v_end_fts: float
    flap_limit_deg: float
    step_s: float
    h_dev_max_ft: float = 0.0
    rpm_min: float = math.inf
    rpm_max: float = -math.inf
    flap_max_deg: float = 0.0
    v_max_fts: float = 0.0
    t_v_end_s: float | None = None
    t_end_s: float = 0.0
    t_flap_limit_s: float | None = None
    v_flap_limit_fts: float | None = None
    time_beyond_flap_limit_s: float = 0.0

    def update(self, rec, t_s: float) -> None:
        st, out = rec.state, rec.rotor_out
        self.h_dev_max_ft = max(self.h_dev_max_ft, abs(st["altitude_ft"] - self.altitude_ref_ft))
        self.rpm_min = min(self.rpm_min, out.rpm)
        self.rpm_max = max(self.rpm_max, out.rpm)
        flap = out.flapping_deg
        self.flap_max_deg = max(self.flap_max_deg, flap)
        if flap > self.flap_limit_deg:
            self.time_beyond_flap_limit_s += self.step_s
            if self.t_flap_limit_s is None:
                self.t_flap_limit_s, self.v_flap_limit_fts = t_s, st["airspeed_fts"]
        self.v_max_fts = max(self.v_max_fts, st["airspeed_fts"])
        if self.t_v_end_s is None and st["airspeed_fts"] >= self.v_end_fts - 2.0:
            self.t_v_end_s = t_s
        self.t_end_s = t_s + self.step_s

    def as_dict(self) -> dict:
        keys = (
            "h_dev_max_ft",
            "rpm_min",
            "rpm_max",
            "flap_max_deg",
            "v_max_fts",
            "t_v_end_s",
            "t_end_s",
            "t_flap_limit_s",
            "v_flap_limit_fts",
            "time_beyond_flap_limit_s",
        )
        vals = {k: getattr(self, k) for k in keys}
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in vals.items()}


def goal_summary(stats: FlightStats, outcome: str, message: str) -> tuple[dict, str]:
    """The goal's verdicts (end speed reached, altitude within 100 ft, flapping within the limit,
    no divergence) and the message of a completed flight."""
    reached = stats.t_v_end_s is not None
    flap_ok = stats.t_flap_limit_s is None
    alt_ok = stats.h_dev_max_ft <= 100.0
    goal = {
        "end_speed_reached": reached,
        "altitude_within_100ft": alt_ok,
        "flapping_within_limit": flap_ok,
        "no_divergence": outcome != "rotor_diverged",
    }
    met = bool(outcome == "completed" and reached and alt_ok and flap_ok)
    if outcome == "completed":
        message = (
            f"reached {stats.v_max_fts:.0f} ft/s"
            if reached
            else f"ended at {stats.v_max_fts:.0f} ft/s (end speed {stats.v_end_fts:g} not reached)"
        )
        message += (
            f"; altitude within {stats.h_dev_max_ft:.0f} ft; rotor {stats.rpm_min:.0f}.."
            f"{stats.rpm_max:.0f} rpm; flapping up to {stats.flap_max_deg:.1f} deg"
        )
        if not flap_ok:
            message += (
                f", beyond the seed's {stats.flap_limit_deg:g} deg from t = {stats.t_flap_limit_s:.1f} s, "
                f"V = {stats.v_flap_limit_fts:.0f} ft/s (flap divergence by sec. 3.1's criterion)"
            )
    return {"goal": goal, "goal_met": met}, message


# ------------------------------------------------------------------ the flight


def _progress_bar(enabled: bool, duration_s: float, name: str):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(
        total=round(duration_s, 2),
        unit="sim s",
        desc=f"fly {name}",
        bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} sim s [{elapsed}<{remaining}]",
    )


def run_loop(
    cosim: CoSimulation, recorder: FlightRecorder, stats: FlightStats, duration_s, altitude_abort_ft, bar
):
    """Step the co-simulation until ``duration_s`` (None: a script's end), a divergence or the
    altitude lost. Returns (outcome, message, error)."""
    airframe, rotor, ctl = cosim.airframe, cosim.rotor, cosim.controller
    t0 = airframe.fdm.get_sim_time()
    n_steps = None if duration_s is None else int(round(duration_s / cosim.step_s))
    k = 0
    try:
        while n_steps is None or k < n_steps:
            rec = cosim.step()
            k += 1
            out, st = rec.rotor_out, rec.state
            t = st["t_s"] - t0
            stats.update(rec, t)
            recorder.write(rec, t, getattr(ctl, "log", {}))
            if bar is not None and k % 100 == 0:
                bar.update(round(min(t + cosim.step_s, bar.total) - bar.n, 2))
            if out.diverged:
                status = rotor.status() if hasattr(rotor, "status") else "diverged"
                return (
                    "rotor_diverged",
                    f"the rotor left autorotation at t = {t:.2f} s, V = {st['airspeed_fts']:.0f} ft/s "
                    f"({status}; flapping {out.flapping_deg:.1f} deg, {out.rpm:.0f} rpm)",
                    None,
                )
            h_dev = st["altitude_ft"] - stats.altitude_ref_ft
            if abs(h_dev) > altitude_abort_ft:
                return (
                    "altitude_lost",
                    f"altitude {h_dev:+.0f} ft off at t = {t:.2f} s, V = {st['airspeed_fts']:.0f} ft/s "
                    f"(rotor lift {out.lift_lbf:.0f} lbf for {st['weight_lbf']:.0f} lb, collective "
                    f"{rec.rotor_in.theta0_deg:.2f} deg)",
                    None,
                )
            if cosim.ended:
                break
    except FlightError as exc:
        return "error", str(exc), exc
    return "completed", "", None


def _check_positive(**values):
    for name, val in values.items():
        if not (
            isinstance(val, int | float) and not isinstance(val, bool) and math.isfinite(val) and val > 0
        ):
            raise InputError(f"{name} = {val!r}: expected a number > 0")


def _finish(
    out_dir, name, rotor, stats, outcome, message, error, notes, summary_extra, plots, wall0, loop_wall0
) -> FlightResult:
    loop_wall = time.perf_counter() - loop_wall0
    wall = time.perf_counter() - wall0
    csv_path = out_dir / "flight.csv"
    goal, message = goal_summary(stats, outcome, message)
    summary = {
        "schedule": name,
        "rotor_backend": rotor.name,
        "outcome": outcome,
        "message": message,
        **summary_extra,
        "step_s": stats.step_s,
        "record_interval_s": stats.step_s,
        "flap_limit_deg": stats.flap_limit_deg,
        **stats.as_dict(),
        "wall_s": wall,
        "loop_wall_s": loop_wall,
        "real_time_factor": stats.t_end_s / wall if wall > 0 else None,
        "loop_real_time_factor": stats.t_end_s / loop_wall if loop_wall > 0 else None,
        "notes": notes,
        **goal,
    }
    (out_dir / "flight_summary.json").write_text(json.dumps(summary, indent=2, default=float) + "\n")
    plot_paths = []
    if plots and stats.t_end_s > 0:
        plot_paths = plot_flight(
            csv_path, out_dir / "flight.png", title=f"{name}: {message}", flap_limit_deg=stats.flap_limit_deg
        )
    result = FlightResult(outcome, message, csv_path, plot_paths, summary, notes)
    if error is not None:
        raise FlightError(f"{error} (time history so far in {csv_path})") from error
    return result


def _fly(
    airframe,
    rotor,
    ctl,
    trim,
    out_dir,
    name,
    step_s,
    duration_s,
    stats,
    extra,
    notes,
    plots,
    progress,
    altitude_abort_ft,
    wall0,
    script: bool,
):
    cosim = CoSimulation(airframe, rotor, ctl, step_s=step_s)
    cosim.script = script
    cosim.last_out = trim.last_out
    recorder = FlightRecorder(out_dir / "flight.csv")
    bar = _progress_bar(
        progress, duration_s if duration_s is not None else extra.get("duration_s", 0.0), name
    )
    loop_wall0 = time.perf_counter()
    try:
        outcome, message, error = run_loop(cosim, recorder, stats, duration_s, altitude_abort_ft, bar)
    finally:
        recorder.close()
        if bar is not None:
            bar.close()
        rotor.close()
    extra = dict(
        extra,
        coupled_trim={
            "iterations": trim.iterations,
            "theta0_deg": trim.theta0_deg,
            "a1_deg": trim.a1_deg,
            "alpha_deg": trim.alpha_deg,
            "pitch_trim_norm": trim.pitch_trim_norm,
            "throttle": trim.throttle,
        },
    )
    return _finish(
        out_dir, name, rotor, stats, outcome, message, error, notes, extra, plots, wall0, loop_wall0
    )


def fly(
    schedule="adverse",
    duration_s: float | None = None,
    out_dir="out/flight",
    rotor_backend: str = "auto",
    fmu_path=None,
    v_start_fts: float | None = None,
    v_end_fts: float | None = None,
    accel_fts2: float = 8.0,
    hold_s: float = 8.0,
    altitude_ft: float = 800.0,
    step_s: float = 0.02,
    jsbsim_dt_s: float = 0.005,
    preroll_s: float = 30.0,
    altitude_abort_ft: float = 500.0,
    progress: bool = True,
    plots: bool = True,
    rotor_cfg=None,
    flap_limit_deg: float = 5.0,
) -> FlightResult:
    """Fly a schedule along a speed profile; see the module docstring. ``rotor_backend``: auto,
    fmu, native or a backend object; ``rotor_cfg``: the rotor flown by either backend (default:
    the seed's). ``flap_limit_deg``: the flapping the goal allows (the seed's 5 deg, sec. 3.1)."""
    sched = load_schedule(schedule)
    v0 = sched.v_min_fts if v_start_fts is None else float(v_start_fts)
    v1 = 700.0 if v_end_fts is None else float(v_end_fts)
    _check_positive(v_start_fts=v0, v_end_fts=v1, accel_fts2=accel_fts2, step_s=step_s)
    if v1 < v0:
        raise InputError(f"v_end_fts = {v1}: must not be below v_start_fts = {v0}")
    profile = SpeedProfile(v_start_fts=v0, v_end_fts=v1, accel_fts2=accel_fts2, hold_s=hold_s)
    if duration_s is None:
        duration_s = profile.ramp_end_s() + 20.0
    if not (math.isfinite(duration_s) and duration_s > 0):
        raise InputError(f"duration = {duration_s!r}: expected a number of seconds > 0")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    wall0 = time.perf_counter()
    rotor, notes = make_backend(rotor_backend, out_dir, fmu_path, rotor_cfg)
    airframe = Airframe(dt_s=jsbsim_dt_s)
    airframe.initialise(altitude_ft, v0)
    alpha_s0, b1_0, theta0_0 = sched.at(v0)
    rotor_lift = float(np.interp(v0, sched.v_fts, sched.lift_lbf))  # the schedule's target
    try:
        trim = coupled_trim(
            rotor,
            airframe,
            v0,
            altitude_ft,
            alpha_s0,
            b1_0,
            theta0_0,
            preroll_s=preroll_s,
            rotor_lift_lbf=rotor_lift,
        )
    except FlightError:
        rotor.close()
        raise
    weight = airframe["inertia/weight-lbs"]
    start_flight(airframe, trim, altitude_ft, v0)
    ctl = FlightControllers(
        schedule=sched,
        profile=profile,
        altitude_ref_ft=altitude_ft,
        step_s=step_s,
        trim=Trim(throttle=trim.throttle, theta0_delta_deg=trim.theta0_deg - theta0_0, a1_deg=trim.a1_deg),
        pitch_ref_deg=trim.alpha_deg,
        rotor_lift_lbf=rotor_lift,
    )
    stats = FlightStats(altitude_ft, v1, flap_limit_deg, step_s)
    extra = {
        "schedule_file_provenance": sched.provenance.get("command", ""),
        "altitude_ref_ft": altitude_ft,
        "weight_lbf": weight,
        "v_start_fts": v0,
        "v_end_fts": v1,
        "accel_fts2": accel_fts2,
        "duration_s": duration_s,
        "jsbsim_dt_s": jsbsim_dt_s,
    }
    return _fly(
        airframe,
        rotor,
        ctl,
        trim,
        out_dir,
        sched.name,
        step_s,
        duration_s,
        stats,
        extra,
        notes,
        plots,
        progress,
        altitude_abort_ft,
        wall0,
        script=False,
    )


def script_end_s(script) -> float | None:
    """The end time of a JSBSim script (its <run end="...">), None without one."""
    import xml.etree.ElementTree as ET

    try:
        run = ET.parse(script).getroot().find("run")
    except (OSError, ET.ParseError) as exc:
        raise FlightError(f"JSBSim script {script}: cannot read it ({exc})") from exc
    if run is None or run.get("end") is None:
        return None
    return float(run.get("end"))


def fly_script(
    script,
    out_dir="out/flight_script",
    rotor_backend: str = "auto",
    fmu_path=None,
    step_s: float = 0.02,
    preroll_s: float = 30.0,
    altitude_abort_ft: float = 500.0,
    progress: bool = True,
    plots: bool = True,
    rotor_cfg=None,
    flap_limit_deg: float = 5.0,
    duration_s: float | None = None,
) -> FlightResult:
    """Fly a JSBSim script with the rotor coupled (module docstring): the script's aircraft and
    initial conditions, its events, its end time (or ``duration_s``, if shorter). The events at
    the start set the rotor's settings the coupled trim starts from; the loops
    (:class:`~integration.controllers.FlightControllers` without a schedule) follow the
    ``ap/...`` commands the script sets."""
    _check_positive(step_s=step_s)
    if duration_s is not None:
        _check_positive(duration_s=duration_s)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    wall0 = time.perf_counter()
    airframe = Airframe(script=script)
    fdm = airframe.fdm
    airframe.advance(airframe.dt_s, script=True)  # the events at t = 0 set the start's commands
    v0, altitude = fdm["velocities/vt-fps"], fdm["position/h-sl-ft"]
    alpha_s0, b1_0, theta0_0 = fdm["ap/alpha-s-cmd-deg"], fdm["fcs/b1-cmd-deg"], fdm["fcs/theta0-cmd-deg"]
    a1_0 = fdm["fcs/a1-cmd-deg"]
    rotor_lift = fdm["ap/rotor-lift-cmd-lbs"]  # the rotor's share of the weight (the wing's the rest)
    end_s = script_end_s(script)
    v_goal = fdm["ap/airspeed-goal-fps"]
    rotor, notes = make_backend(rotor_backend, out_dir, fmu_path, rotor_cfg)
    airframe.initialise(altitude, v0)  # level at the script's start, engines running
    try:
        trim = coupled_trim(
            rotor,
            airframe,
            v0,
            altitude,
            alpha_s0,
            b1_0,
            theta0_0,
            a1_0,
            preroll_s=preroll_s,
            rotor_lift_lbf=rotor_lift,
        )
    except FlightError:
        rotor.close()
        raise
    weight = airframe["inertia/weight-lbs"]
    fdm["fcs/a1-cmd-deg"] = a1_0
    start_flight(airframe, trim, altitude, v0)
    # the script's degrees stay the script's; the trim's corrections start the loops' integrators
    fdm["fcs/theta0-cmd-deg"] = theta0_0
    fdm["fcs/a1-cmd-deg"] = a1_0
    ctl = FlightControllers(
        schedule=None,
        profile=None,
        altitude_ref_ft=altitude,
        step_s=step_s,
        trim=Trim(
            throttle=trim.throttle, theta0_delta_deg=trim.theta0_deg - theta0_0, a1_deg=trim.a1_deg - a1_0
        ),
        pitch_ref_deg=trim.alpha_deg,
        rotor_lift_lbf=rotor_lift,
    )
    stats = FlightStats(altitude, v_goal if v_goal > 0 else v0, flap_limit_deg, step_s)
    extra = {
        "script": str(Path(script)),
        "altitude_ref_ft": altitude,
        "weight_lbf": weight,
        "v_start_fts": v0,
        "script_end_s": end_s,
        "duration_s": duration_s if duration_s is not None else end_s,
    }
    return _fly(
        airframe,
        rotor,
        ctl,
        trim,
        out_dir,
        Path(script).stem,
        step_s,
        duration_s,
        stats,
        extra,
        notes,
        plots,
        progress,
        altitude_abort_ft,
        wall0,
        script=True,
    )


def read_flight(csv_path) -> dict:
    with Path(csv_path).open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        return {}
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def _running_mean(x, n):
    if n <= 1 or len(x) < n:
        return x
    c = np.cumsum(np.insert(x, 0, 0.0))
    out = np.empty_like(x)
    out[n - 1 :] = (c[n:] - c[:-n]) / n
    out[: n - 1] = out[n - 1]
    return out


def plot_flight(csv_path, png_path, title: str = "", flap_limit_deg: float = 5.0) -> list:
    """Time histories of a flight.csv: speed, altitude, rotor speed and flapping, the rotor's
    settings, rotor lift and drag, throttle and elevator."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = read_flight(csv_path)
    if not d:
        return []
    t = d["time_s"]
    fig, ax = plt.subplots(4, 2, figsize=(12, 11), sharex=True)
    ax = ax.ravel()
    ax[0].plot(t, d["airspeed_fts"], label="airspeed")
    if "cmd_v_cmd_fts" in d:
        ax[0].plot(t, d["cmd_v_cmd_fts"], "--", label="command")
    ax[0].set_ylabel("airspeed, ft/s")
    ax[0].legend(loc="lower right")
    ax[1].plot(t, d["altitude_ft"])
    h0 = d["altitude_ft"][0]
    ax[1].axhspan(h0 - 100, h0 + 100, color="g", alpha=0.1, label="+-100 ft")
    ax[1].set_ylabel("altitude, ft")
    ax[1].legend(loc="lower right")
    ax[2].plot(t, d["rpm"])
    ax[2].set_ylabel("rotor speed, rpm")
    ax[3].plot(t, d["flapping_deg"], label="max |beta| (last rev.)")
    ax[3].axhline(flap_limit_deg, color="r", ls=":", label=f"limit {flap_limit_deg:g} deg (seed sec. 3.1)")
    ax[3].set_ylabel("flapping, deg")
    ax[3].legend(loc="upper left")
    ax[4].plot(t, d["theta0_deg"], label="theta0")
    ax[4].plot(t, d["B1_deg"], label="B1")
    ax[4].plot(t, d["alpha_s_deg"], label="alpha_s")
    ax[4].plot(t, d["A1_deg"], label="A1", lw=0.8)
    ax[4].set_ylabel("rotor settings, deg")
    ax[4].legend(loc="lower left", ncol=2)
    ax[5].plot(t, d["rotor_lift_lbf"], label="lift (seed 2.2.2)")
    ax[5].plot(t, d["rotor_drag_lbf"], label="drag (seed 2.2.2)")
    n_avg = max(1, int(round(1.0 / max(float(np.median(np.diff(t))), 1e-3))))
    ax[5].plot(
        t, _running_mean(d["rotor_lift_wind_lbf"], n_avg), lw=0.8, label="lift from hub force (1 s mean)"
    )
    ax[5].plot(
        t, _running_mean(d["rotor_drag_wind_lbf"], n_avg), lw=0.8, label="drag incl. H-force (1 s mean)"
    )
    ax[5].set_ylabel("rotor force, lbf")
    ax[5].legend(loc="upper left", fontsize=8)
    ax[6].plot(t, d["throttle"], label="throttle")
    ax[6].plot(t, d["elevator"], label="elevator")
    ax[6].set_ylabel("control, norm")
    ax[6].legend(loc="upper left")
    ax[7].plot(t, d["theta_deg"], label="pitch")
    ax[7].plot(t, d["alpha_deg"], label="alpha")
    ax[7].plot(t, d["phi_deg"], label="roll")
    ax[7].plot(t, d["mast_tilt_deg"], label="mast tilt")
    ax[7].set_ylabel("attitude, deg")
    ax[7].legend(loc="upper left", ncol=2)
    for a in ax[6:]:
        a.set_xlabel("time, s")
    for a in ax:
        a.grid(alpha=0.3)
    if np.any(d["diverged"] > 0):
        td = t[np.argmax(d["diverged"] > 0)]
        for a in ax:
            a.axvline(td, color="r", lw=1)
    if len(title) > 110:  # two lines: the schedule and outcome, then the details
        cut = title.rfind(";", 0, 110)
        title = title[: cut + 1] + "\n" + title[cut + 1 :].strip() if cut > 0 else title
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    png_path = Path(png_path)
    fig.savefig(png_path, dpi=110)
    plt.close(fig)
    return [png_path]


def summary_line(result: FlightResult) -> str:
    s = result.summary
    rtf, loop = s.get("real_time_factor"), s.get("loop_real_time_factor")
    speed = f" ({rtf:.0f}x real time, the closed loop alone {loop:.0f}x)" if rtf and loop else ""
    script = s.get("script")
    what = f"{s['schedule']} schedule" if not script else f"script {Path(script).name}"
    return (
        f"{what} ({s['rotor_backend']} rotor): {result.outcome}: {result.message}; "
        f"{s['t_end_s']:.1f} s flown in {s['wall_s']:.1f} s{speed}; wrote {result.csv_path}"
    )


__all__ = [
    "fly",
    "fly_script",
    "coupled_trim",
    "FlightResult",
    "plot_flight",
    "read_flight",
    "REQUIRED_COLUMNS",
    "summary_line",
]


def cli_main(args) -> int:
    """``rotor-fmu fly``: 0 when the flight met its goal, 1 when it ran but did not (the message
    says why), 2 on errors (raised as RotorFmuError and printed by the CLI).

    ``--script FILE.xml`` flies a JSBSim script; ``--schedule adverse|fixed`` the shipped script
    of that schedule, unless a speed profile option (--v-end, --accel, --altitude) is given: then,
    as with ``--schedule FILE.csv``, the schedule along that profile."""
    profile = {"v_end_fts": args.v_end, "accel_fts2": args.accel, "altitude_ft": args.altitude}
    profile = {k: v for k, v in profile.items() if v is not None}
    common = dict(
        out_dir=None,
        rotor_backend=args.rotor_backend,
        fmu_path=args.fmu,
        step_s=args.step,
        progress=not args.no_progress,
        duration_s=args.duration,
    )
    script = args.script
    if script is None and str(args.schedule) in SCHEDULE_NAMES and not profile:
        script = shipped_script(str(args.schedule))
    if script is not None:
        if profile:
            raise InputError("--v-end, --accel and --altitude go with a schedule; a script sets its own")
        common["out_dir"] = args.out or f"out/flight_{Path(str(script)).stem}"
        result = fly_script(script, **common)
    else:
        common["out_dir"] = args.out or f"out/flight_{Path(str(args.schedule)).stem}"
        result = fly(args.schedule, **common, **profile)
    for note in result.notes:
        print(f"note: {note}")
    print(summary_line(result))
    for p in result.plot_paths:
        print(f"plot: {p}")
    return 0 if result.goal_met else 1
