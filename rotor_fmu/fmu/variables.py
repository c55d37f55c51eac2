"""The FMU variables: one table for every FMU and every FMU user.

Names, types, causality, units (with their SI definitions), descriptions, value
references, the input limits and the verdict codes of both FMUs -- the pythonfmu
``AutorotatingRotor`` (:mod:`rotor_fmu.fmu.slave`) and the native ``AutorotatingRotorNative``
(C, :mod:`rotor_fmu.fmu.native`) -- and of their users: the builders, the batch runner
(:mod:`rotor_fmu.fmu.batch`) and the flight harness's ``FmuRotor``. This module imports
neither pythonfmu nor numpy. :func:`c_header` writes the same table as the C header
``rotor_fmu/fmu/sources/fmu_variables.h`` (committed; ``python -m rotor_fmu.fmu.variables``
writes it again and a test checks that it is fresh).

Adding a variable is one entry below: inputs carry the CaseInputs field they set (the hub
rates: the rate of ``Simulation.set_hub_rates``) and its limits from :mod:`rotor_fmu.limits`,
outputs the key of ``Simulation.instantaneous()`` they report, parameters their rotor-file key
``section.key``. Value references are the
variables' positions in :data:`VARIABLES` (both FMUs use them).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from ..limits import HUB_RATE_LIMITS as _HUB_RATE_LIMITS
from ..limits import INPUT_LIMITS as _CASE_LIMITS
from ..units import DEG, FT_M, G_FTS2, HP_FTLBFS, LBF_N, RPM, SLUG_KG
from ..verdicts import CODES, FAILURES, NAMES  # noqa: F401 - FAILURES re-exported

MODEL_NAME = "AutorotatingRotor"  # the pythonfmu FMU
NATIVE_MODEL_NAME = "AutorotatingRotorNative"  # the native (C) FMU
CONFIG_FILE = "rotor.json"  # the rotor the FMU was built with, in its resources

# Verdict codes of the `verdict` output: the engine's (rotor_fmu.verdicts, seed sec. 3.1)
VERDICT_CODES = CODES
VERDICT_NAMES = NAMES

# ---------------------------------------------------------------- units and types
# unit -> (exponents of the SI base units, factor to SI): value_SI = factor * value
UNITS: dict[str, tuple[dict[str, int], float]] = {
    "deg": ({"rad": 1}, DEG),
    "rad/s": ({"rad": 1, "s": -1}, 1.0),
    "rpm": ({"rad": 1, "s": -1}, RPM),
    "ft": ({"m": 1}, FT_M),
    "ft/s": ({"m": 1, "s": -1}, FT_M),
    "slug/ft3": ({"kg": 1, "m": -3}, SLUG_KG / FT_M**3),
    "lbf": ({"kg": 1, "m": 1, "s": -2}, LBF_N),
    "lbf.ft": ({"kg": 1, "m": 2, "s": -2}, LBF_N * FT_M),
    "hp": ({"kg": 1, "m": 2, "s": -3}, HP_FTLBFS * LBF_N * FT_M),
    "slug.ft2": ({"kg": 1, "m": 2}, SLUG_KG * FT_M**2),
    "s": ({"s": 1}, 1.0),
    "1/rad": ({"rad": -1}, 1.0),
    "1": ({}, 1.0),
}


@dataclass(frozen=True)
class Variable:
    """One FMU variable. ``quantity`` and ``unit`` (Real only) give its declared type
    ``{quantity}_{unit}`` in the model description."""

    name: str
    type: str  # Real | Integer | Boolean | String
    causality: str  # input | parameter | output
    description: str
    quantity: str | None = None
    unit: str | None = None
    key: str | None = (
        None  # inputs: CaseInputs field (or hub rate); outputs: key of Simulation.instantaneous()
    )

    @property
    def config_key(self) -> str | None:
        """Parameters named section.key: that key of the rotor file."""
        return self.name if self.causality == "parameter" and "." in self.name else None

    @property
    def declared_type(self) -> str | None:
        return f"{self.quantity}_{self.unit.replace('/', '_per_').replace('.', '_')}" if self.unit else None

    @property
    def value_reference(self) -> int:
        """The variable's value reference in both FMUs: its position in VARIABLES."""
        return _VR[self.name]

    @property
    def limits(self) -> tuple[float, float, bool] | None:
        """Inputs: (low, high, low_inclusive) of the allowed range (high inclusive, inf: none)."""
        if self.causality != "input":
            return None
        lim = _FIELD_LIMITS[self.key]
        return lim.low, lim.high, lim.low_inclusive


_FIELD_LIMITS = {**_CASE_LIMITS, **_HUB_RATE_LIMITS}


def _r(name, causality, unit, quantity, description, key=None):
    return Variable(name, "Real", causality, description, quantity, unit, key)

    return Variable(name, "Real", causality, description, quantity, unit, key)


INPUTS = (
    _r("theta0", "input", "deg", "Angle", "collective pitch theta_0 (eq. 5)", "theta0_deg"),
    _r(
        "B1",
        "input",
        "deg",
        "Angle",
        "longitudinal cyclic: pitch = theta0 - A1 cos(psi) - B1 sin(psi) "
        "(eq. 5); B1 < 0 is the seed's adverse cyclic",
        "b1_deg",
    ),
    _r("A1", "input", "deg", "Angle", "lateral cyclic (eq. 5)", "a1_deg"),
    _r(
        "alpha_s",
        "input",
        "deg",
        "Angle",
        "shaft angle of attack; > 0 tilts the disc back, air coming up through it",
        "alpha_s_deg",
    ),
    _r("V", "input", "ft/s", "Velocity", "true airspeed, >= 0", "v_fts"),
    _r("rho", "input", "slug/ft3", "Density", "air density, > 0", "density_slugft3"),
    _r(
        "speed_of_sound",
        "input",
        "ft/s",
        "Velocity",
        "speed of sound (element Mach numbers), > 0",
        "speed_of_sound_fts",
    ),
)
CASE_INPUTS = INPUTS  # the CaseInputs fields
# The moving hub (used only with the parameter hub_motion = true): the hub's roll and pitch rates
# in the rotor's axes (Simulation.set_hub_rates), appended in one block.
HUB_MOTION_INPUTS = (
    _r(
        "p_hub",
        "input",
        "rad/s",
        "AngularVelocity",
        "hub roll rate about the rotor's x axis (forward along the in-plane wind; positive right side "
        "down); only with hub_motion = true",
        "p_hub_rad_s",
    ),
    _r(
        "q_hub",
        "input",
        "rad/s",
        "AngularVelocity",
        "hub pitch rate about the rotor's y axis (starboard; positive nose up: the mast tilting back); "
        "only with hub_motion = true",
        "q_hub_rad_s",
    ),
)
INPUTS = INPUTS + HUB_MOTION_INPUTS

# Parameters: the rotor file's keys (rotor_fmu/data/seed_rotor.toml), named section.key.
PARAMETERS = (
    _r("rotor.radius_ft", "parameter", "ft", "Length", "rotor radius R (Table 1)"),
    Variable("rotor.blades", "Integer", "parameter", "number of blades b (Table 1)"),
    _r("rotor.chord_ft", "parameter", "ft", "Length", "blade chord c, constant along the blade (Table 1)"),
    _r(
        "rotor.twist_deg",
        "parameter",
        "deg",
        "Angle",
        "linear twist: pitch + twist_deg * r/R (Table 1: none)",
    ),
    _r("rotor.cutout_ft", "parameter", "ft", "Length", "cut-out radius (Table 1)"),
    _r("rotor.hinge_offset_ft", "parameter", "ft", "Length", "flapping hinge offset e (Table 1)"),
    _r(
        "rotor.blade_weight_moment_lbft",
        "parameter",
        "lbf.ft",
        "Moment",
        "blade weight moment W d_CM (eq. 1, Table 1)",
    ),
    _r(
        "rotor.flap_inertia_slugft2",
        "parameter",
        "slug.ft2",
        "MomentOfInertia",
        "blade flapping inertia I_h (eq. 1, Table 1)",
    ),
    _r(
        "rotor.polar_inertia_slugft2",
        "parameter",
        "slug.ft2",
        "MomentOfInertia",
        "polar moment of inertia I_P, blades and hub (eq. 2, Table 1)",
    ),
    _r(
        "rotor.tip_loss",
        "parameter",
        "1",
        "Ratio",
        "tip-loss factor B: lift integrated to B R (eqs. 1, 2, 9)",
    ),
    Variable(
        "airfoil.table",
        "String",
        "parameter",
        "C81 airfoil table: a path relative to the FMU's "
        "resources folder, or absolute; empty: the linear section below (sec. 2.3)",
    ),
    _r(
        "airfoil.lift_slope_per_rad",
        "parameter",
        "1/rad",
        "LiftCurveSlope",
        "lift slope a of the linear section cl = a alpha (used when airfoil.table is empty)",
    ),
    _r(
        "airfoil.drag",
        "parameter",
        "1",
        "Ratio",
        "drag coefficient of the linear section (used when airfoil.table is empty)",
    ),
    Variable(
        "inflow.model",
        "String",
        "parameter",
        "inflow model (sec. 2.1.2): pitt-peters, pitt-peters-dynamic, uniform or none",
    ),
    _r(
        "inflow.relaxation_time_s",
        "parameter",
        "s",
        "Time",
        "lag on the quasi-static inflow update (see rotor_fmu/inflow.py)",
    ),
    Variable("numerics.elements", "Integer", "parameter", "blade elements from the cut-out to the tip"),
    _r(
        "criteria.initial_rpm",
        "parameter",
        "rpm",
        "RotationalSpeed",
        "initial rotor speed Omega_ini (sec. 2.2.1; sec. 3.1: 470 rpm)",
    ),
    _r(
        "criteria.dt_s",
        "parameter",
        "s",
        "Time",
        "internal time step of the engine (sec. 3.1: 1e-3 s), <= 0.01 s",
    ),
    _r(
        "criteria.flap_limit_deg",
        "parameter",
        "deg",
        "Angle",
        "flapping limit of the steady test (sec. 3.1: 5 deg)",
    ),
    Variable(
        "criteria.flap_check",
        "String",
        "parameter",
        "how the flapping limit is applied: settled "
        "(|beta| over the steady window), amplitude (half the flapping range) or always (every step)",
    ),
    _r(
        "criteria.flap_hard_limit_deg",
        "parameter",
        "deg",
        "Angle",
        "|beta| beyond which the flapping has diverged, checked every step",
    ),
    _r(
        "criteria.steady_rpm_band",
        "parameter",
        "rpm",
        "RotationalSpeed",
        "steady: rotor speed varies by less than this over the window (sec. 3.1: 0.1 rpm)",
    ),
    _r("criteria.steady_window_s", "parameter", "s", "Time", "the steady test's window (sec. 3.1: 3 s)"),
    _r(
        "criteria.t_max_s",
        "parameter",
        "s",
        "Time",
        "timeout verdict after this simulated time (only with stop_at_verdict)",
    ),
    _r("criteria.min_rpm", "parameter", "rpm", "RotationalSpeed", "below: verdict rotor_stall"),
    _r("criteria.max_rpm", "parameter", "rpm", "RotationalSpeed", "above: verdict overspeed"),
    Variable(
        "stop_at_verdict",
        "Boolean",
        "parameter",
        "true: the seed's TSM run, the case freezes at its "
        "first verdict (steady included) as in rotor-fmu case; false: co-simulation, a steady rotor "
        "keeps marching and follows its inputs",
    ),
    Variable(
        "clamp_mach",
        "Boolean",
        "parameter",
        "false: a blade element beyond the airfoil table's "
        "Mach range discards the step; true: the engine clamps it to the table's last Mach and "
        "counts it in mach_clamped",
    ),
    Variable(
        "hub_motion",
        "Boolean",
        "parameter",
        "false: the seed's flapping equation (eq. 1, a hub fixed in space; p_hub and q_hub must be 0); "
        "true: the moving-hub form, the hub rates p_hub and q_hub act on the flapping and the loads",
    ),
)
OUTPUTS = (
    _r("Omega", "output", "rad/s", "AngularVelocity", "rotor speed", "omega_rad_s"),
    _r("rpm", "output", "rpm", "RotationalSpeed", "rotor speed", "rpm"),
    _r(
        "azimuth",
        "output",
        "deg",
        "Angle",
        "azimuth psi of blade 1 in [0, 360): from downwind, counter-clockwise seen from above",
        "azimuth_deg",
    ),
    _r(
        "thrust",
        "output",
        "lbf",
        "Force",
        "instantaneous thrust T_ins along the shaft, positive up (eq. 9)",
        "thrust_lbf",
    ),
    _r(
        "thrust_avg",
        "output",
        "lbf",
        "Force",
        "thrust averaged over the last revolution, T_ave (sec. 2.2.1)",
        "thrust_avg_lbf",
    ),
    _r(
        "lift",
        "output",
        "lbf",
        "Force",
        "rotor lift L_R = T_ave cos(alpha_T), alpha_T = alpha_s + "
        "(beta_max - beta_min)/2 (sec. 2.2.2), last revolution",
        "lift_lbf",
    ),
    _r(
        "drag",
        "output",
        "lbf",
        "Force",
        "rotor drag D_R = T_ave sin(alpha_T) (sec. 2.2.2), last revolution",
        "drag_lbf",
    ),
    _r("lift_to_drag", "output", "1", "Ratio", "L_R / D_R, last revolution", "lift_to_drag"),
    _r(
        "torque",
        "output",
        "lbf.ft",
        "Torque",
        "instantaneous aerodynamic torque about the shaft, positive driving the rotor (eq. 2)",
        "torque_lbft",
    ),
    _r(
        "torque_avg",
        "output",
        "lbf.ft",
        "Torque",
        "torque averaged over the last revolution",
        "torque_avg_lbft",
    ),
    _r("power", "output", "hp", "Power", "rotor power D_R V, last revolution", "power_hp"),
    _r("mu", "output", "1", "Ratio", "advance ratio V cos(alpha_s) / (Omega R)", "mu"),
    _r(
        "lambda",
        "output",
        "1",
        "Ratio",
        "inflow ratio through the disc, positive up: V sin(alpha_s)/(Omega R) - lambda_0",
        "lambda",
    ),
    _r("CT", "output", "1", "Ratio", "thrust coefficient T / (rho pi Omega^2 R^4) (sec. 2.2.1)", "ct"),
    _r("beta_1", "output", "deg", "Angle", "flapping angle of blade 1, positive up", "beta_1_deg"),
    _r(
        "beta_max",
        "output",
        "deg",
        "Angle",
        "largest flapping angle of any blade, last revolution",
        "beta_max_deg",
    ),
    _r(
        "beta_min",
        "output",
        "deg",
        "Angle",
        "smallest flapping angle of any blade, last revolution",
        "beta_min_deg",
    ),
    _r(
        "a0",
        "output",
        "deg",
        "Angle",
        "coning: blade 1 beta = a0 - a1 cos(psi) - b1 sin(psi), last revolution",
        "a0_deg",
    ),
    _r(
        "a1",
        "output",
        "deg",
        "Angle",
        "longitudinal flapping (back tilt of the tip-path plane), last revolution",
        "a1_deg",
    ),
    _r("b1", "output", "deg", "Angle", "lateral flapping, last revolution", "b1_deg"),
    _r("hub_Fx", "output", "lbf", "Force", "hub force along shaft x (forward), instantaneous", "hub_fx_lbf"),
    _r(
        "hub_Fy", "output", "lbf", "Force", "hub force along shaft y (starboard), instantaneous", "hub_fy_lbf"
    ),
    _r(
        "hub_Fz",
        "output",
        "lbf",
        "Force",
        "hub force along shaft z (down the shaft; the thrust gives hub_Fz < 0), instantaneous",
        "hub_fz_lbf",
    ),
    _r(
        "hub_Mx",
        "output",
        "lbf.ft",
        "Moment",
        "hub rolling moment about shaft x, positive right side "
        "down, from the hinge shear at the hinge offset, instantaneous",
        "hub_mx_lbft",
    ),
    _r(
        "hub_My",
        "output",
        "lbf.ft",
        "Moment",
        "hub pitching moment about shaft y, positive nose up, instantaneous",
        "hub_my_lbft",
    ),
    _r(
        "hub_Mz",
        "output",
        "lbf.ft",
        "Moment",
        "hub moment about the shaft: 0, a free-wheeling rotor passes no torque to the airframe",
        "hub_mz_lbft",
    ),
    Variable(
        "steady",
        "Boolean",
        "output",
        "the steady test of sec. 3.1 holds now (rotor speed within "
        "the band over the window, flapping within the limit)",
    ),
    Variable(
        "diverged",
        "Boolean",
        "output",
        "the engine stopped on flap divergence, rotor stall or overspeed; its state and outputs are frozen",
    ),
    Variable(
        "verdict",
        "Integer",
        "output",
        "engine status: 0 running, 1 steady, 2 flap_divergence, "
        "3 rotor_stall, 4 overspeed, 5 timeout (stop_at_verdict only)",
    ),
    Variable(
        "mach_clamped",
        "Integer",
        "output",
        "element evaluations so far beyond the airfoil table's Mach range (clamped; only with clamp_mach)",
    ),
)
# Thrust and hub loads averaged over the last communication step (the engine steps of the last
# doStep): what a coupled airframe should hold over the step. Appended in one block.
STEP_MEAN_OUTPUTS = tuple(
    _r(f"{name}_step", "output", unit, quantity, f"{name}, the mean over the last communication step", key)
    for name, unit, quantity, key in (
        ("thrust", "lbf", "Force", "thrust_step_lbf"),
        ("hub_Fx", "lbf", "Force", "hub_fx_step_lbf"),
        ("hub_Fy", "lbf", "Force", "hub_fy_step_lbf"),
        ("hub_Fz", "lbf", "Force", "hub_fz_step_lbf"),
        ("hub_Mx", "lbf.ft", "Moment", "hub_mx_step_lbft"),
        ("hub_My", "lbf.ft", "Moment", "hub_my_step_lbft"),
        ("hub_Mz", "lbf.ft", "Moment", "hub_mz_step_lbft"),
    )
)
OUTPUTS = OUTPUTS + STEP_MEAN_OUTPUTS


VARIABLES = INPUTS + PARAMETERS + OUTPUTS
_VR = {v.name: i for i, v in enumerate(VARIABLES)}
BY_NAME = {v.name: v for v in VARIABLES}
REAL_OUTPUTS = tuple(v for v in OUTPUTS if v.type == "Real")
DISCRETE_OUTPUTS = tuple(v for v in OUTPUTS if v.type != "Real")  # steady, diverged, verdict, ...

# inputs: FMU name -> CaseInputs field (the hub rates: FMU name -> set_hub_rates argument's field);
# outputs: FMU name -> Simulation.instantaneous() key
INPUT_FIELDS = {v.name: v.key for v in CASE_INPUTS}
HUB_RATE_FIELDS = {v.name: v.key for v in HUB_MOTION_INPUTS}
OUTPUT_KEYS = {v.name: v.key for v in OUTPUTS if v.key is not None}
# input limits by FMU name: (low, high, low_inclusive)
INPUT_LIMITS = {v.name: v.limits for v in INPUTS}

# The default inputs: a case that settles into steady autorotation (seed Table 1 rotor).
DEFAULT_INPUTS = {
    "theta0": 0.0,
    "B1": 0.0,
    "A1": 0.0,
    "alpha_s": 10.0,
    "V": 200.0,
    "p_hub": 0.0,
    "q_hub": 0.0,
}
DEFAULT_STOP_TIME_S = 100.0  # the default case is steady after about 85 s (seed criteria)
DEFAULT_STEP_S = 0.01


def parameter_starts(data: dict) -> dict:
    """Start values of the parameters from a rotor dict (profile keys given as tables are left out)."""
    values = {}
    for v in PARAMETERS:
        if v.config_key is None:
            continue
        sec, key = v.config_key.split(".")
        if sec == "airfoil":
            af = data["airfoil"]
            if key == "table":
                values[v.name] = af.get("table", "")
            else:
                lin = af.get("linear", {"lift_slope_per_rad": 5.73, "drag": 0.012})
                values[v.name] = float(lin[key])
            continue
        value = data[sec][key]
        if isinstance(value, list):  # a chord or twist table: not a scalar parameter
            continue
        values[v.name] = value if v.type in ("String", "Integer") else float(value)
    values["stop_at_verdict"] = False
    values["clamp_mach"] = False
    values["hub_motion"] = False
    return values


def input_problem(name: str, value) -> str | None:
    """None if ``value`` is allowed for the input ``name``, else the FMUs' message (the same
    check and words as the engine's, :data:`rotor_fmu.limits.INPUT_LIMITS`)."""
    return _FIELD_LIMITS[BY_NAME[name].key].problem(name, value, prefix="input ")


def variables_markdown() -> str:
    """The variables table of docs/fmu.md (name, causality, type, unit, meaning)."""
    rows = ["| name | causality | type | unit | meaning |", "| --- | --- | --- | --- | --- |"]
    for v in VARIABLES:
        unit = v.unit or ""
        rows.append(f"| `{v.name}` | {v.causality} | {v.type} | {unit} | {v.description} |")
    return "\n".join(rows)


# ---------------------------------------------------------------- the C header
C_HEADER = Path(__file__).resolve().parent / "sources" / "fmu_variables.h"


def _c_name(name: str) -> str:
    return "".join(ch if ch.isalnum() else "_" for ch in name)  # case kept: A1 (input), a1 (output)


def _c_double(x: float) -> str:
    return "INFINITY" if x == math.inf else repr(float(x))


def _c_string(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def native_guid() -> str:
    """The native FMU's guid: a hash of its model name, the package version and the variable table
    (a binary answers only to the model description of the same variables)."""
    import hashlib
    import uuid

    from .. import __version__

    text = repr((NATIVE_MODEL_NAME, __version__, VARIABLES, VERDICT_CODES))
    return "{" + str(uuid.UUID(hashlib.sha256(text.encode()).hexdigest()[:32])) + "}"


def c_header() -> str:
    """The table as C: value references, the inputs' limits, the verdict codes, the units'
    conversion factors used by the native FMU (generated; do not edit the header by hand)."""
    # the inputs come first: value references 0 .. RF_N_INPUTS - 1 (the native model relies on it)
    assert all(v.value_reference == i for i, v in enumerate(INPUTS))
    lines = [
        "/* The FMU variable table (rotor_fmu/fmu/variables.py) as C. GENERATED: do not edit;",
        " * `python -m rotor_fmu.fmu.variables` writes it again. */",
        "#ifndef ROTOR_FMU_VARIABLES_H",
        "#define ROTOR_FMU_VARIABLES_H",
        "",
        "#include <math.h>",
        "",
        f'#define RF_MODEL_NAME "{NATIVE_MODEL_NAME}"',
        f'#define RF_GUID "{native_guid()}"',
        f"#define RF_N_VARIABLES {len(VARIABLES)}",
        f"#define RF_N_INPUTS {len(INPUTS)}",
        f"#define RF_N_PARAMETERS {len(PARAMETERS)}",
        f"#define RF_N_OUTPUTS {len(OUTPUTS)}",
        f"#define RF_DEFAULT_STOP_TIME_S {_c_double(DEFAULT_STOP_TIME_S)}",
        f"#define RF_DEFAULT_STEP_S {_c_double(DEFAULT_STEP_S)}",
        "",
        "/* value references */",
        "enum rf_vr {",
    ]
    lines += [
        f"    RF_VR_{_c_name(v.name)} = {i}, /* {v.causality} {v.type} {v.unit or ''} */"
        for i, v in enumerate(VARIABLES)
    ]
    lines += ["};", "", "/* verdict codes of the `verdict` output (seed sec. 3.1) */", "enum rf_verdict {"]
    lines += [f"    RF_VERDICT_{name.upper()} = {code}," for name, code in VERDICT_CODES.items()]
    lines += [
        "};",
        "",
        "typedef enum { RF_REAL, RF_INTEGER, RF_BOOLEAN, RF_STRING } rf_type;",
        "typedef enum { RF_INPUT, RF_PARAMETER, RF_OUTPUT } rf_causality;",
        "",
        "typedef struct {",
        "    const char *name;",
        "    rf_type type;",
        "    rf_causality causality;",
        '    const char *unit; /* "" when none */',
        "    double low, high; /* inputs: the allowed range (high inclusive; INFINITY: none) */",
        "    int low_inclusive;",
        "} rf_variable;",
        "",
        "static const rf_variable RF_VARIABLES[RF_N_VARIABLES] = {",
    ]
    types = {"Real": "RF_REAL", "Integer": "RF_INTEGER", "Boolean": "RF_BOOLEAN", "String": "RF_STRING"}
    caus = {"input": "RF_INPUT", "parameter": "RF_PARAMETER", "output": "RF_OUTPUT"}
    for v in VARIABLES:
        lo, hi, lo_incl = v.limits if v.limits else (-math.inf, math.inf, True)
        lo_c = "-INFINITY" if lo == -math.inf else _c_double(lo)
        lines.append(
            f"    {{{_c_string(v.name)}, {types[v.type]}, {caus[v.causality]}, {_c_string(v.unit or '')}, "
            f"{lo_c}, {_c_double(hi)}, {int(lo_incl)}}},"
        )
    lines += [
        "};",
        "",
        "/* unit conversions (rotor_fmu/units.py) */",
        f"#define RF_DEG {DEG!r}",
        f"#define RF_RPM {RPM!r}",
        f"#define RF_HP_FTLBFS {HP_FTLBFS!r}",
        f"#define RF_G_FTS2 {G_FTS2!r}",
        "",
        "#endif",
        "",
    ]
    return "\n".join(lines)


def write_c_header(path: Path = C_HEADER) -> Path:
    path.write_text(c_header())
    return path


if __name__ == "__main__":
    print(write_c_header())
