"""Speed of periodic solutions, continuation and line envelopes (rotor_fmu.periodic).

    .venv/bin/python benchmarks/bench_periodic.py               # a 100-solution branch + 4 programme lines
    .venv/bin/python benchmarks/bench_periodic.py --lines 12    # more of the programme's lines
    .venv/bin/python benchmarks/bench_periodic.py --lines all   # every line of sweeps/seed_programme.toml
    .venv/bin/python benchmarks/bench_periodic.py --seed-inertia-factor 0.1   # reduced-inertia seeds
    .venv/bin/python benchmarks/bench_periodic.py --compare A.windows.csv B.windows.csv

Measured:

1. one shooting solve of the headline case from the TSM's state after 8 s (warm start excluded);
2. one continuation of 100 solutions (alpha_s 10, B1 0, V 300 ft/s, theta0 from 2.5 deg down);
3. line envelopes (every steady window to 0.02 deg) of lines of sweeps/seed_programme.toml, spread
   evenly over the file's order, each over its grid block's theta0 range; the whole programme's
   time is extrapolated from their mean (one process, ``--workers 1``-like: no parallel kernel).

The whole programme in a process pool, timed end to end (docs/benchmarks.md, "line envelopes"):

    /usr/bin/time .venv/bin/rotor-fmu envelope --lines programme --out out/programme --seed-inertia-factor 0.1

Results go to stdout with the machine and its load (uptime); docs/benchmarks.md quotes them.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "benchmarks"))

from bench_sweep import machine  # noqa: E402

from rotor_fmu.periodic.continuation import trace_branch  # noqa: E402
from rotor_fmu.periodic.envelope import line_envelope  # noqa: E402
from rotor_fmu.periodic.shooting import Shooter, tsm_warm_start  # noqa: E402
from rotor_fmu.simulation import CaseInputs  # noqa: E402


def load() -> str:
    return "load average " + ", ".join(f"{x:.2f}" for x in os.getloadavg())


def programme_lines():
    """(alpha_s, B1, V, A1, theta0 from, theta0 to) of every line of sweeps/seed_programme.toml, as
    rotor-fmu envelope --lines programme runs them."""
    from rotor_fmu.periodic.lines import programme_lines as lines

    keys = ("alpha_s_deg", "b1_deg", "v_fts", "a1_deg", "theta0_from_deg", "theta0_to_deg")
    return [tuple(ln[k] for k in keys) for ln in lines()]


def compare_windows(a_path, b_path, resolution_deg: float = 0.02) -> list[str]:
    """Where two OUT.windows.csv of the same lines differ in their windows: the lines whose windows
    differ in number or in what ends them, or whose edges are more than resolution_deg apart.
    Empty when the envelopes agree to the resolution."""
    import csv

    def lines(path):
        out = {}
        with open(path, newline="") as fh:
            for r in csv.DictReader(fh):
                key = tuple(float(r[k]) for k in ("alpha_s_deg", "b1_deg", "v_fts", "a1_deg"))
                out.setdefault(key, [])
                if r["window"] != "0":
                    out[key].append(
                        (float(r["theta0_lo_deg"]), float(r["theta0_hi_deg"]), r["lo_reason"], r["hi_reason"])
                    )
        return out

    a, b = lines(a_path), lines(b_path)
    if set(a) != set(b):
        return [f"different lines: {sorted(set(a) ^ set(b))}"]
    bad = []
    for key in a:
        wa, wb = a[key], b[key]
        if len(wa) != len(wb) or any(x[2:] != y[2:] for x, y in zip(wa, wb)):
            bad.append(f"{key}: {wa} != {wb}")
        elif any(max(abs(x[0] - y[0]), abs(x[1] - y[1])) > resolution_deg + 1e-9 for x, y in zip(wa, wb)):
            bad.append(f"{key}: edges {wa} vs {wb}")
    return bad


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lines", default="4", help="how many programme lines (or 'all')")
    ap.add_argument(
        "--seed-time",
        type=float,
        metavar="S",
        help="TSM seeds after S simulated s (default: to their verdicts)",
    )
    ap.add_argument(
        "--seed-inertia-factor",
        type=float,
        metavar="F",
        help="TSM seeds by the reduced-inertia transient F x I_P (default: the seed's plain TSM)",
    )
    ap.add_argument(
        "--compare",
        nargs=2,
        metavar="WINDOWS.csv",
        help="only compare the windows of two rotor-fmu envelope runs to 0.02 deg",
    )
    args = ap.parse_args()
    if args.compare:
        bad = compare_windows(*args.compare)
        for b in bad:
            print(b)
        print(f"{len(bad)} lines whose windows differ beyond 0.02 deg")
        return 1 if bad else 0
    print(machine())
    print(time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "|", load())

    case = CaseInputs(theta0_deg=-12.9, b1_deg=-15.0, alpha_s_deg=2.0, v_fts=700.0)
    x0, _ = tsm_warm_start(case, t_s=8.0)
    sh = Shooter(case)
    sh.solve(x0)  # compiled code loaded, simulations built
    t = time.perf_counter()
    sol = sh.solve(x0)
    print(f"shooting, headline case: {time.perf_counter() - t:.3f} s ({sol.iterations} Newton iterations)")

    t = time.perf_counter()
    br = trace_branch(
        CaseInputs(theta0_deg=2.5, b1_deg=0.0, alpha_s_deg=10.0, v_fts=300.0),
        "theta0_deg",
        2.5,
        -20.0,
        max_points=100,
    )
    dt = time.perf_counter() - t
    print(
        f"continuation: {len(br.points)} solutions in {dt:.1f} s ({len(br.points) / dt:.1f} per s), "
        f"{br._cont.shooter.evaluations} revolution marches | {load()}"
    )

    from rotor_fmu.study import Method

    seeds = Method(args.seed_inertia_factor).checked()
    lines = programme_lines()
    n = len(lines) if args.lines == "all" else int(args.lines)
    step = max(1, len(lines) // n)
    chosen = lines[::step][:n]
    times = []
    for a, b, v, a1, hi, lo in chosen:
        t = time.perf_counter()
        env = line_envelope(a, b, v, hi, lo, a1_deg=a1, seed_time_s=args.seed_time, seed_method=seeds)
        times.append(time.perf_counter() - t)
        print(f"  {times[-1]:6.1f} s  {env.summary()}")
    mean = sum(times) / len(times)
    print(
        f"line envelopes: {len(times)} lines, mean {mean:.1f} s per line; the programme's {len(lines)} "
        f"lines: ~{mean * len(lines) / 60:.0f} min in one process | {load()}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
