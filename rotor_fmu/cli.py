"""The ``rotor-fmu`` command: a thin layer over the Python API.

Every error the user can act on (:class:`~rotor_fmu.errors.RotorFmuError`) is printed
as one line, without a traceback, and the command exits with status 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from .errors import InputError, RotorFmuError


def _case(args) -> int:
    from .rotor import load_config
    from .simulation import CaseInputs, Simulation

    cfg = load_config(args.rotor)
    case = CaseInputs(
        theta0_deg=args.theta0, b1_deg=args.b1, alpha_s_deg=args.alpha_s, v_fts=args.v, a1_deg=args.a1
    )
    sim = Simulation([case], cfg, inflow=args.inflow)
    result = sim.run()[0]
    if args.json:
        print(json.dumps(result.to_json_dict()))
    else:
        print(format_result(result))
    return 0


def format_result(r) -> str:
    def f(x, spec):
        return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)

    inp = r.inputs
    lines = [
        f"case: theta0 = {inp['theta0_deg']:g} deg, B1 = {inp['b1_deg']:g} deg, A1 = {inp['a1_deg']:g} deg, "
        f"alpha_s = {inp['alpha_s_deg']:g} deg, V = {inp['v_fts']:g} ft/s",
        f"verdict: {r.status} after {r.t_verdict_s:.2f} s ({r.revolutions} revolutions)",
        f"rotor speed {f(r.omega_rpm, '.2f')} rpm, mu = {f(r.mu, '.4f')}, lambda = {f(r.lambda_, '.5f')}",
        f"thrust {f(r.thrust_lbf, '.1f')} lbf (CT = {f(r.ct, '.6f')}), lift {f(r.lift_lbf, '.1f')} lbf, "
        f"drag {f(r.drag_lbf, '.1f')} lbf, L/D {f(r.lift_to_drag, '.2f')}",
        f"power {f(r.power_hp, '.1f')} hp, mean torque {f(r.torque_lbft, '.2f')} lbf.ft",
        f"flapping (last revolution) {f(r.beta_min_deg, '.2f')} .. {f(r.beta_max_deg, '.2f')} deg; "
        f"a0 = {f(r.a0_deg, '.3f')}, a1 = {f(r.a1_deg, '.3f')}, b1 = {f(r.b1_deg, '.3f')} deg",
        f"flapping (transient) {f(r.transient_beta_min_deg, '.2f')} .. "
        f"{f(r.transient_beta_max_deg, '.2f')} deg",
    ]
    if r.mach_clamped_elements:
        lines.append(
            f"note: {r.mach_clamped_elements} element evaluations beyond the table's Mach range "
            "(clamped to its last Mach)"
        )
    return "\n".join(lines)


def build_parser() -> argparse.ArgumentParser:
    from . import __version__
    from .inflow import MODEL_CODES

    parser = argparse.ArgumentParser(
        prog="rotor-fmu", description="Transient simulation of a rotor in forward autorotation (TSM)."
    )
    parser.add_argument("--version", action="version", version=f"rotor-fmu {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("case", help="run one case to its verdict (steady, flap_divergence, ...)")
    p.add_argument("--theta0", type=float, required=True, metavar="DEG", help="collective pitch, deg")
    p.add_argument("--b1", type=float, required=True, metavar="DEG", help="longitudinal cyclic B1, deg")
    p.add_argument("--alpha-s", type=float, required=True, metavar="DEG", help="shaft angle, deg")
    p.add_argument("--v", type=float, required=True, metavar="FT_PER_S", help="airspeed, ft/s")
    p.add_argument("--a1", type=float, default=0.0, metavar="DEG", help="lateral cyclic A1, deg")
    p.add_argument("--rotor", metavar="FILE.toml", help="rotor file (default: the seed's Table 1)")
    p.add_argument("--inflow", choices=sorted(MODEL_CODES), help="inflow model (default: the rotor file's)")
    p.add_argument("--json", action="store_true", help="print one JSON object as the last line")
    p.set_defaults(func=_case)

    def _module_command(name):  # the sweep and plot modules load only when their command runs
        def run(args):
            import importlib

            return importlib.import_module(f"rotor_fmu.{name}").cli_main(args)

        return run

    p = sub.add_parser(
        "sweep",
        help="run a grid of cases across processes (Dask); resumable CSV results",
        description="Every combination of the axes (each a list a,b,c or an inclusive range "
        "START:STOP:STEP; write a range starting with '-' as --theta0=-2:-10:-0.5), or the "
        "grid of a TOML sweep file. Started again with the same --out, a sweep skips the "
        "finished cases.",
    )
    p.add_argument(
        "--file", metavar="SWEEP.toml", help="sweep file with [[grid]] blocks (instead of the axes)"
    )
    p.add_argument("--alpha-s", metavar="LIST", help="shaft angles, deg (e.g. 10,5,2,0)")
    p.add_argument("--b1", metavar="LIST", help="longitudinal cyclic B1, deg (e.g. 0 or 0:-15:-3)")
    p.add_argument("--theta0", metavar="LIST", help="collective pitch, deg (e.g. 4:-20:-0.5)")
    p.add_argument("--v", metavar="LIST", help="airspeed, ft/s (e.g. 100:620:40)")
    p.add_argument("--a1", metavar="LIST", help="lateral cyclic A1, deg (default 0)")
    p.add_argument("--rotor", metavar="FILE.toml", help="rotor file (default: the seed's Table 1)")
    p.add_argument("--out", required=True, metavar="FILE.csv", help="results file (appended; resumed)")
    p.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="processes of a local Dask cluster (default: one per core; 0: this process, no Dask)",
    )
    p.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask cluster, e.g. tcp://host:8786")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--chunk-size", type=int, metavar="N", help="cases per task (default: automatic, <= 16)")
    p.add_argument(
        "--fast-transient",
        type=float,
        metavar="FACTOR",
        help="beyond the seed: march the transient with FACTOR x the polar inertia (e.g. 0.1), "
        "then confirm steady cases with the true one",
    )
    p.add_argument(
        "--bisect",
        action="store_true",
        help="beyond the seed: find each (alpha_s, B1, V) line's steady theta0 range by bisection",
    )
    p.add_argument(
        "--coarse-step",
        type=float,
        default=2.0,
        metavar="DEG",
        help="with --bisect: first scan every DEG of theta0 (default 2)",
    )
    p.set_defaults(func=_module_command("sweep"))

    p = sub.add_parser("plot", help="the seed's Figs. 2-10 from a results file; Figs. 11-16 for one case")
    p.add_argument("results", metavar="RESULTS.csv", help="a rotor-fmu sweep results file")
    p.add_argument("--out", required=True, metavar="DIR", help="folder for the PNG files")
    p.add_argument(
        "--figure",
        type=int,
        nargs="+",
        metavar="N",
        help="figure numbers 2-16 (default: every one of 2-10 the results have data for)",
    )
    p.add_argument(
        "--case",
        metavar="alpha_s=..,theta0=..,b1=..,v=..",
        help="the case of Figs. 11-16 (default the seed's alpha_s=2,theta0=-13.25,b1=-15,v=700)",
    )
    p.add_argument(
        "--rotor", metavar="FILE.toml", help="rotor for Figs. 11-16 (default: the results' metadata)"
    )
    p.add_argument("--b1", type=float, default=0.0, metavar="DEG", help="B1 of Figs. 2, 3, 10 (default 0)")
    p.set_defaults(func=_module_command("plots"))

    p = sub.add_parser(
        "build-fmu",
        help="write AutorotatingRotor.fmu (pythonfmu) and AutorotatingRotorNative.fmu (C), FMI 2.0 FMUs",
    )
    p.add_argument("--out", default="fmus", metavar="DIR", help="output folder (default: fmus)")
    p.add_argument(
        "--rotor",
        metavar="FILE.toml",
        help="rotor giving the FMU's parameter defaults (default: the seed's Table 1)",
    )
    p.add_argument(
        "--only",
        choices=("native", "python"),
        help="build one FMU: native (C, any FMI 2.0 host; needs a C compiler, not pythonfmu) or "
        "python (pythonfmu, Python hosts); default both",
    )
    p.set_defaults(func=_module_command("fmu.build"))

    p = sub.add_parser(
        "fly",
        help="fly the JSBSim compound gyroplane with the rotor from 200 to 700 ft/s",
        description="A level acceleration at constant altitude along a rotor schedule "
        "(integration/fly.py). Writes DIR/flight.csv, flight.png and flight_summary.json. "
        "Exit status 0: goal met (end speed, altitude within 100 ft, flapping within 5 deg); "
        "1: the flight ran but missed it; 2: error.",
    )
    p.add_argument(
        "--schedule",
        default="adverse",
        metavar="adverse|fixed|FILE.csv",
        help="adverse (B1 0 -> -15 deg, seed Fig. 9) or fixed (B1 = 0), or a schedule file",
    )
    p.add_argument("--duration", type=float, metavar="S", help="simulated seconds (default: the ramp + 10 s)")
    p.add_argument("--out", metavar="DIR", help="output folder (default: out/flight_SCHEDULE)")
    p.add_argument(
        "--rotor-backend",
        default="auto",
        choices=("auto", "fmu", "native"),
        help="the FMU through fmpy, or the engine itself (default auto: the FMU if it builds)",
    )
    p.add_argument("--fmu", metavar="FILE.fmu", help="the FMU to fly (default: build one in DIR)")
    p.add_argument(
        "--script",
        metavar="FILE.xml",
        help="a JSBSim script to fly with the rotor coupled (--schedule adverse|fixed: the shipped "
        "integration/scripts/adverse.xml, fixed.xml)",
    )
    p.add_argument(
        "--v-end",
        type=float,
        metavar="FT_PER_S",
        help="end speed (default 700; flies the schedule, not its script)",
    )
    p.add_argument("--accel", type=float, metavar="FT_PER_S2", help="acceleration (default 8; as --v-end)")
    p.add_argument("--altitude", type=float, metavar="FT", help="altitude (default 800 ft; as --v-end)")
    p.add_argument("--step", type=float, default=0.02, metavar="S", help="communication step (default 0.02)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=lambda a: __import__("integration.fly", fromlist=["cli_main"]).cli_main(a))

    _add_continue_command(sub)
    _add_envelope_command(sub)
    # -- further subcommands register here (sweep, plot, build-fmu, fly) --
    return parser


def _add_continue_command(sub) -> None:
    """``rotor-fmu continue``: periodic solutions along one input (rotor_fmu.periodic.cli)."""
    p = sub.add_parser(
        "continue",
        help="beyond the seed: a branch of periodic solutions along one input, through folds",
        description="Periodic solutions (stable or not) by shooting, continued by pseudo-arclength "
        "along one input from --from towards --to, through folds; stops at the range's ends, the "
        "flapping bound or the rotor-speed limits. One CSV row per solution: the case --json keys, "
        "stable, max_multiplier, fold, wind-axis lift and drag. Cheap to rerun (about 20 solutions "
        "per second); the file is rewritten.",
    )
    p.add_argument(
        "--along",
        required=True,
        metavar="INPUT",
        help="theta0, b1, alpha_s, a1, v or density (the input to continue along)",
    )
    p.add_argument("--from", dest="from_", type=float, required=True, metavar="X", help="start value")
    p.add_argument("--to", type=float, required=True, metavar="X", help="end value")
    p.add_argument("--theta0", type=float, metavar="DEG", help="collective pitch, deg")
    p.add_argument("--b1", type=float, metavar="DEG", help="longitudinal cyclic B1, deg")
    p.add_argument("--alpha-s", type=float, metavar="DEG", help="shaft angle, deg")
    p.add_argument("--v", type=float, metavar="FT_PER_S", help="airspeed, ft/s")
    p.add_argument("--a1", type=float, metavar="DEG", help="lateral cyclic A1, deg (default 0)")
    p.add_argument(
        "--density", type=float, metavar="SLUG_PER_FT3", help="air density (default: rotor file's)"
    )
    p.add_argument("--rotor", metavar="FILE.toml", help="rotor file (default: the seed's Table 1)")
    p.add_argument("--out", required=True, metavar="FILE.csv", help="branch file (rewritten)")
    p.add_argument(
        "--flap-bound", type=float, default=20.0, metavar="DEG", help="stop beyond this flapping (default 20)"
    )
    p.add_argument(
        "--max-points", type=int, default=400, metavar="N", help="at most N solutions (default 400)"
    )
    p.add_argument("--dp-max", type=float, metavar="X", help="largest change of the input per step")
    p.add_argument(
        "--bounds",
        type=lambda t: __import__("rotor_fmu.periodic.cli", fromlist=["x"]).parse_bounds(t),
        metavar="LO,HI",
        help="stop when the input leaves LO..HI (default: --from..--to widened by 10 %% each side)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=lambda a: __import__("rotor_fmu.periodic.cli", fromlist=["cli_main"]).cli_main(a))


def _add_envelope_command(sub) -> None:
    """``rotor-fmu envelope``: every steady window of lines (rotor_fmu.periodic.lines)."""
    from .periodic.lines import add_arguments

    p = sub.add_parser(
        "envelope",
        help="beyond the seed: every steady collective window of (alpha_s, B1, V) lines, edges to 0.02 deg",
        description="Envelopes that cannot step over a window: TSM seeds every 0.5 deg, each seed's "
        "periodic solution continued over the line, every change of the seed's criteria bisected to "
        "the resolution (docs/periodic.md). Lines from a lines file (--lines FILE.toml, or "
        "'programme'), or one line (--alpha-s, --b1, --v, --theta0 FROM,TO). Writes OUT.csv (every "
        "solution, the sweeps' results format), OUT.windows.csv (every window and what ends it) and "
        "OUT.lines/ (one JSON per finished line: run the same command again to resume).",
    )
    add_arguments(p)
    p.set_defaults(func=lambda a: __import__("rotor_fmu.periodic.lines", fromlist=["cli_main"]).cli_main(a))


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    args.argv = list(sys.argv[1:] if argv is None else argv)  # the command line, for the records
    try:
        return args.func(args)
    except RotorFmuError as exc:
        print(f"rotor-fmu: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("rotor-fmu: interrupted", file=sys.stderr)
        return 130


__all__ = ["main", "build_parser", "InputError"]

if __name__ == "__main__":
    sys.exit(main())
