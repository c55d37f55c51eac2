"""A parameter variation of the AutorotatingRotor FMU through fmpy on Dask.

The pattern of fmpy's own example (fmpy/examples/parameter_variation.py), through
rotor_fmu.fmu.batch: extract the FMU once, split the cases into chunks of a dask.bag,
instantiate the FMU once per chunk and reset it between cases. The FMU runs with
stop_at_verdict = true (the seed's TSM run, sec. 3.1), so each case ends at its verdict.

    .venv/bin/rotor-fmu build-fmu --out fmus
    .venv/bin/python examples/fmu_batch_dask.py --theta0 4,2,0,-2 --v 200,300 --alpha-s 10 --fast --check

--fast marches the transient with a polar inertia of 300 slug.ft2 and a 1 s steady window
(the polar inertia only shapes the transient, seed sec. 3.0): a case then takes seconds, not
minutes. --check runs the same cases through the engine directly (rotor_fmu.simulation.run_batch,
what `rotor-fmu sweep` runs) and compares the verdicts.
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time

from rotor_fmu.errors import RotorFmuError
from rotor_fmu.fmu.batch import run_fmu_cases
from rotor_fmu.simulation import CaseInputs
from rotor_fmu.sweep import parse_axis

FAST = {"rotor.polar_inertia_slugft2": 300.0, "criteria.steady_window_s": 1.0, "criteria.t_max_s": 30.0}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default="fmus/AutorotatingRotor.fmu")
    ap.add_argument(
        "--theta0", default="4,2,0,-2", help="collective, deg (a list a,b,c or a range START:STOP:STEP)"
    )
    ap.add_argument("--b1", default="0", help="longitudinal cyclic, deg")
    ap.add_argument("--alpha-s", default="10", help="shaft angle, deg")
    ap.add_argument("--v", default="200,300", help="airspeed, ft/s")
    ap.add_argument(
        "--fast", action="store_true", help="polar inertia 300 slug.ft2, 1 s steady window, 30 s at most"
    )
    ap.add_argument("--chunks", type=int, default=4, help="dask.bag partitions (one FMU instance each)")
    ap.add_argument("--check", action="store_true", help="compare with the engine run directly")
    args = ap.parse_args(argv)
    try:
        axes = [
            parse_axis(a, n)
            for a, n in (
                (args.alpha_s, "--alpha-s"),
                (args.b1, "--b1"),
                (args.theta0, "--theta0"),
                (args.v, "--v"),
            )
        ]
        cases = [
            CaseInputs(theta0_deg=th, b1_deg=b1, alpha_s_deg=al, v_fts=v)
            for al, b1, th, v in itertools.product(*axes)
        ]
        params = FAST if args.fast else {}
        t0 = time.perf_counter()
        rows = run_fmu_cases(args.fmu, cases, parameters=params, n_chunks=args.chunks, progress=True)
        wall = time.perf_counter() - t0
    except RotorFmuError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"\n{len(rows)} cases through the FMU in {wall:.1f} s\n")
    print(
        f"{'alpha_s':>7} {'B1':>5} {'theta0':>6} {'V':>6}  {'verdict':<16} {'t':>6} {'rpm':>7} "
        f"{'lift':>8} {'L/D':>6}"
    )
    for r in rows:
        print(
            f"{r['input_alpha_s_deg']:7g} {r['input_b1_deg']:5g} {r['input_theta0_deg']:6g} "
            f"{r['input_v_fts']:6g}  {r['status']:<16} {r['t_verdict_s']:6.2f} {r['rpm']:7.1f} "
            f"{r['lift']:8.0f} {r['lift_to_drag']:6.2f}"
        )
    if args.check:
        from rotor_fmu.rotor import load_config
        from rotor_fmu.simulation import run_batch

        cfg = load_config()
        if args.fast:
            cfg = cfg.replace(
                rotor={"polar_inertia_slugft2": 300.0}, criteria={"steady_window_s": 1.0, "t_max_s": 30.0}
            )
        native = run_batch(cases, cfg)
        same = [r["status"] == n.status for r, n in zip(rows, native, strict=True)]
        print(f"\nverdicts equal to the engine's: {sum(same)} of {len(same)}")
        return 0 if all(same) else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
