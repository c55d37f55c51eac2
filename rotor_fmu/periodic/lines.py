"""Envelopes of a list of (alpha_s, B1, V) lines: every collective window with a steady periodic
solution by the seed's criteria, each edge to a stated resolution (rotor_fmu.periodic.envelope),
in a process pool, resumable; ``rotor-fmu envelope`` and ``tools/line_envelopes.py`` are its
command line (the same options).

    .venv/bin/rotor-fmu envelope --lines sweeps/seed_claim_lines.toml --out out/claims
    .venv/bin/rotor-fmu envelope --alpha-s 2 --b1 -15 --v 700 --theta0=-11,-16 --out out/headline
    .venv/bin/python tools/line_envelopes.py --lines sweeps/fig9_schedule_lines.toml --out out/fig9

A lines file is TOML: ``description`` and ``[[line]]`` tables with ``alpha_s``, ``b1``, ``v``
(deg, deg, ft/s; ``a1`` optional), ``theta0 = [from, to]`` (deg) and optional ``items`` (a
label). Or one line: ``--alpha-s``, ``--b1``, ``--v``, ``--theta0=FROM,TO`` (``--a1``, default 0;
write the range with ``=`` when it starts with a minus). Writes, beside ``--out``:

* ``OUT.csv``: every periodic solution of every traced branch, in the results format of
  ``rotor-fmu sweep`` (read by rotor_fmu.study.read_rows; ``status`` from the seed's criteria
  on the solution), then the solution's own columns (``stable``, ``max_multiplier``, ``fold``,
  ``branch`` per line, ``branch_index`` along it, ...);
* ``OUT.windows.csv``: one row per window (or one row for a line without any): its edges, what
  ends each, rpm and lift ranges, and per line the largest mu, rpm, lift and L/D of its steady
  solutions, and the grid-only verdict beside it (``grid_*``: the TSM seeds, every
  ``--seed-step`` deg from the seed's start, that were steady);
* ``OUT.csv.meta.json`` and ``OUT.windows.csv.meta.json``: the rotor's physics record, the
  command, the periodic code's sha256;
* ``OUT.lines/``: one JSON per finished line, so that a run started again skips those (resume).

``--rows`` and ``--cache`` put the rows and the finished lines elsewhere (e.g. under out/).

``--seed-inertia-factor F`` marches the seeds with the reduced-inertia transient (polar inertia
F x I_P, every steady or undecided case then confirmed with the true I_P and the seed's criteria:
rotor_fmu.study.Method): about five times cheaper than the seed's plain TSM and it settles the
slow low-speed transients that time out at the seed's 120 s, so the envelopes find windows there
(docs/periodic.md compares the whole programme both ways). The ``grid_*`` columns are then that
method's verdicts, not the plain TSM's. Default: the plain TSM.

``--lines programme`` takes the lines of the seed's whole programme (sweeps/seed_programme.toml:
every alpha_s, B1, V, A1 of each grid block over its block's theta0 range, 376 lines):

    .venv/bin/rotor-fmu envelope --lines programme --out out/programme --seed-inertia-factor 0.1

``--workers N`` (default: the usable cores) hands the lines out one at a time to N processes, one
thread each (the kernel is serial per line). Each finished line is written to the cache as it ends
(atomically), so Ctrl-C or a kill loses only the lines still running; the outputs are written in
the lines file's order, the same as with one process.

Deterministic: the TSM seeds and the continuation are (``wall_s`` is a timing, not a result).
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import math
import multiprocessing
import os
import shlex
import signal
import sys
import time
from pathlib import Path

from ..airfoil import section_from_config
from ..errors import InputError, RotorFmuError
from ..rotor import load_config, read_toml
from ..study import COLUMNS, Method, physics_record
from ..study.results import cell_text

HERE = Path(__file__).resolve().parent
#: the repository holding the sweep files (an editable install; ``--lines programme`` needs it)
REPO = HERE.parent.parent

WINDOW_COLUMNS = [
    "items",
    "alpha_s_deg",
    "b1_deg",
    "v_fts",
    "a1_deg",
    "theta0_from_deg",
    "theta0_to_deg",
    "resolution_deg",
    "window",
    "theta0_lo_deg",
    "theta0_hi_deg",
    "lo_reason",
    "hi_reason",
    "omega_min_rpm",
    "omega_max_rpm",
    "lift_min_lbf",
    "lift_max_lbf",
    "line_steady_solutions",
    "line_mu_max",
    "line_omega_max_rpm",
    "line_lift_max_lbf",
    "line_lift_to_drag_max",
    "seeds",
    "seeds_settled",
    "grid_steady",
    "grid_theta0_min_deg",
    "grid_theta0_max_deg",
    "grid_steady_theta0_deg",
    "branches",
    "folds",
    "wall_s",
]


def load_lines(path) -> list[dict]:
    """The lines of a lines file (module docstring), checked."""
    p = Path(path)
    data = read_toml(p, "lines file")
    lines = data.get("line")
    if not isinstance(lines, list) or not lines:
        raise InputError(f"lines file {p}: no [[line]] tables (give alpha_s, b1, v, theta0 = [from, to])")
    out = []
    for i, ln in enumerate(lines, start=1):
        where = f"lines file {p} [[line]] {i}"
        unknown = set(ln) - {"items", "alpha_s", "b1", "v", "a1", "theta0"}
        if unknown:
            raise InputError(f"{where}: unknown key(s) {', '.join(sorted(unknown))}")
        try:
            th = ln["theta0"]
            rec = {
                "items": str(ln.get("items", "")),
                "alpha_s_deg": float(ln["alpha_s"]),
                "b1_deg": float(ln["b1"]),
                "v_fts": float(ln["v"]),
                "a1_deg": float(ln.get("a1", 0.0)),
                "theta0_from_deg": float(th[0]),
                "theta0_to_deg": float(th[1]),
            }
        except (KeyError, TypeError, ValueError, IndexError):
            raise InputError(
                f"{where}: needs alpha_s, b1, v (numbers) and theta0 = [from, to] (deg)"
            ) from None
        out.append(rec)
    return out


#: the seed's whole programme, for ``--lines programme``
PROGRAMME_FILE = REPO / "sweeps" / "seed_programme.toml"


def programme_lines(path=PROGRAMME_FILE) -> list[dict]:
    """The lines of a sweep file's grid blocks: every (alpha_s, B1, V, A1) of each block, over the
    block's theta0 range from its largest to its smallest collective (deg, ft/s), in block order."""
    import itertools

    from ..sweep import load_sweep_file

    if not Path(path).is_file():
        raise InputError(f"--lines programme: the programme's sweep file {path} is not here")
    spec = load_sweep_file(Path(path))
    out = []
    for block in spec.grid.blocks:
        th = block.axes["theta0_deg"]
        for a, b, v, a1 in itertools.product(
            block.axes["alpha_s_deg"], block.axes["b1_deg"], block.axes["v_fts"], block.axes["a1_deg"]
        ):
            out.append(
                {
                    "items": "",
                    "alpha_s_deg": float(a),
                    "b1_deg": float(b),
                    "v_fts": float(v),
                    "a1_deg": float(a1),
                    "theta0_from_deg": float(max(th)),
                    "theta0_to_deg": float(min(th)),
                }
            )
    return out


def line_key(rec: dict) -> str:
    return "alpha{alpha_s_deg:g}_b1{b1_deg:g}_v{v_fts:g}_a1{a1_deg:g}".format(**rec)


def periodic_sources_sha256() -> str:
    """The periodic-solution code the envelopes came from (its .py files, by content)."""
    h = hashlib.sha256()
    for f in sorted(HERE.glob("*.py")):
        h.update(f.name.encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def run_line(
    rec: dict,
    cfg,
    resolution_deg: float,
    seed_step_deg: float,
    seed_time_s: float | None = None,
    seed_inertia_factor: float | None = None,
) -> dict:
    from .envelope import line_envelope

    t0 = time.time()
    env = line_envelope(
        rec["alpha_s_deg"],
        rec["b1_deg"],
        rec["v_fts"],
        rec["theta0_from_deg"],
        rec["theta0_to_deg"],
        a1_deg=rec["a1_deg"],
        cfg=cfg,
        resolution_deg=resolution_deg,
        seed_step_deg=seed_step_deg,
        seed_time_s=seed_time_s,
        seed_method=Method(seed_inertia_factor).checked(),
    )
    rows = env.rows()
    steady = [r for r in rows if r.get("status") == "steady"]

    def most(key):
        vals = [r[key] for r in steady if r.get(key) is not None and math.isfinite(r[key])]
        return max(vals) if vals else None

    return {
        "line": rec,
        "resolution_deg": resolution_deg,
        "seed_step_deg": seed_step_deg,
        "seed_time_s": seed_time_s,
        "seed_inertia_factor": seed_inertia_factor,
        "windows": [
            {
                "theta0_lo_deg": w.theta0_lo_deg,
                "theta0_hi_deg": w.theta0_hi_deg,
                "lo_reason": w.lo_reason,
                "hi_reason": w.hi_reason,
                "omega_rpm_range": list(w.omega_rpm_range),
                "lift_lbf_range": list(w.lift_lbf_range),
            }
            for w in env.windows
        ],
        "summary": env.summary(),
        "seeds": [list(s) for s in env.seeds],
        "branches": len(env.branches),
        "folds": sum(len(b.folds) for b in env.branches),
        "steady_solutions": len(steady),
        "mu_max": most("mu"),
        "omega_max_rpm": most("omega_rpm"),
        "lift_max_lbf": most("lift_lbf"),
        "lift_to_drag_max": most("lift_to_drag"),
        "rows": rows,
        "wall_s": round(time.time() - t0, 1),
    }


def window_rows(res: dict) -> list[dict]:
    ln = res["line"]
    grid = [t for t, s in res["seeds"] if s == "steady"]
    base = {
        **ln,
        "resolution_deg": res["resolution_deg"],
        "line_steady_solutions": res["steady_solutions"],
        "line_mu_max": res["mu_max"],
        "line_omega_max_rpm": res["omega_max_rpm"],
        "line_lift_max_lbf": res["lift_max_lbf"],
        "line_lift_to_drag_max": res["lift_to_drag_max"],
        "seeds": len(res["seeds"]),
        "seeds_settled": sum(1 for _, s in res["seeds"] if s in ("steady", "flap_divergence")),
        # the grid-only verdict: the TSM seeds (every seed_step_deg, the seed's start) found steady
        "grid_steady": len(grid),
        "grid_theta0_min_deg": min(grid, default=None),
        "grid_theta0_max_deg": max(grid, default=None),
        "grid_steady_theta0_deg": ";".join(f"{t:g}" for t in sorted(grid)),
        "branches": res["branches"],
        "folds": res["folds"],
        "wall_s": res["wall_s"],
    }
    if not res["windows"]:
        return [{**base, "window": 0}]
    return [
        {
            **base,
            "window": k + 1,
            "theta0_lo_deg": w["theta0_lo_deg"],
            "theta0_hi_deg": w["theta0_hi_deg"],
            "lo_reason": w["lo_reason"],
            "hi_reason": w["hi_reason"],
            "omega_min_rpm": w["omega_rpm_range"][0],
            "omega_max_rpm": w["omega_rpm_range"][1],
            "lift_min_lbf": w["lift_lbf_range"][0],
            "lift_max_lbf": w["lift_lbf_range"][1],
        }
        for k, w in enumerate(res["windows"])
    ]


def _plain(o):
    """numpy scalars in the rows -> Python numbers for JSON."""
    if hasattr(o, "item"):
        return o.item()
    raise TypeError(f"{type(o).__name__} is not JSON serialisable")


def _write_csv(path: Path, columns: list[str], rows: list[dict]) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for r in rows:
            w.writerow([cell_text(r.get(c)) for c in columns])
    tmp.replace(path)


def _write_line(f: Path, res: dict) -> None:
    """One finished line into the cache, atomically (a kill mid-write leaves no half file)."""
    tmp = f.with_name(f"{f.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(res, default=_plain))
    tmp.replace(f)


#: the kernel is serial per line: one thread per worker process
_ONE_THREAD = {
    k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")
}

_job: dict = {}  # the worker's line settings (set once per process by _init_worker)


def _init_worker(cfg, resolution_deg: float, seed_step_deg: float, seed_time_s, seed_inertia_factor) -> None:
    os.environ.update(_ONE_THREAD)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's: it stops the pool
    _job.update(cfg=cfg, args=(resolution_deg, seed_step_deg, seed_time_s, seed_inertia_factor))


def _work(task: tuple[int, dict, str]) -> tuple[int, dict]:
    i, rec, cache_file = task
    res = run_line(rec, _job["cfg"], *_job["args"])
    _write_line(Path(cache_file), res)
    return i, res


def default_workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


def run_lines(
    lines,
    cfg,
    line_dir: Path,
    resolution_deg,
    seed_step_deg,
    seed_time_s=None,
    workers=1,
    progress=True,
    seed_inertia_factor=None,
):
    """The results of every line, in the lines' order: from the cache where a line is there with
    the same line, resolution and seeds (step, time, inertia factor), else computed (by
    ``workers`` processes when > 1, the costliest lines first) and cached."""
    results: list = [None] * len(lines)
    todo = []
    for i, rec in enumerate(lines):
        f = line_dir / (line_key(rec) + ".json")
        if f.is_file():
            res = json.loads(f.read_text())
            same = (
                res.get("line"),
                res.get("resolution_deg"),
                res.get("seed_step_deg"),
                res.get("seed_time_s"),
                res.get("seed_inertia_factor"),
            )
            if same == (rec, resolution_deg, seed_step_deg, seed_time_s, seed_inertia_factor):
                results[i] = res
                continue
        todo.append((i, rec, str(f)))
    t0 = time.time()
    done = len(lines) - len(todo)
    if progress and done:
        print(f"[{done}/{len(lines)}] from the cache {line_dir}", file=sys.stderr)

    def report(res):
        if progress:
            print(
                f"[{done}/{len(lines)} {time.time() - t0:.0f} s] {res['summary']} ({res['wall_s']} s)",
                file=sys.stderr,
            )

    workers = max(1, min(int(workers), len(todo)))
    if workers == 1:
        for i, rec, f in todo:
            res = run_line(rec, cfg, resolution_deg, seed_step_deg, seed_time_s, seed_inertia_factor)
            _write_line(Path(f), res)
            results[i] = res
            done += 1
            report(res)
        return results
    ctx = multiprocessing.get_context("fork" if sys.platform.startswith("linux") else "spawn")
    saved = {k: os.environ.get(k) for k in _ONE_THREAD}
    os.environ.update(_ONE_THREAD)  # spawned workers start with one thread
    try:
        pool = ctx.Pool(
            workers,
            initializer=_init_worker,
            initargs=(cfg, resolution_deg, seed_step_deg, seed_time_s, seed_inertia_factor),
        )
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v

    def stop(signum, frame):  # a kill stops the pool as Ctrl-C does: no worker left behind
        raise KeyboardInterrupt

    old_term = signal.signal(signal.SIGTERM, stop)
    try:
        for i, res in pool.imap_unordered(_work, todo, chunksize=1):
            results[i] = res
            done += 1
            report(res)
        pool.close()
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()
        signal.signal(signal.SIGTERM, old_term)
    return results


def add_arguments(ap) -> None:
    """The options of ``rotor-fmu envelope`` and tools/line_envelopes.py."""
    which = ap.add_argument_group("the lines (a lines file, or one line)")
    which.add_argument(
        "--lines",
        metavar="LINES.toml",
        help="lines file, or 'programme': the lines of sweeps/seed_programme.toml",
    )
    which.add_argument("--alpha-s", type=float, metavar="DEG", help="one line's shaft angle, deg")
    which.add_argument("--b1", type=float, metavar="DEG", help="one line's longitudinal cyclic B1, deg")
    which.add_argument("--v", type=float, metavar="FT_PER_S", help="one line's airspeed, ft/s")
    which.add_argument("--a1", type=float, default=0.0, metavar="DEG", help="one line's A1, deg (0)")
    which.add_argument("--theta0", metavar="FROM,TO", help="one line's collective range, deg (e.g. -11,-16)")
    ap.add_argument(
        "--out", required=True, metavar="OUT", help="output stem: OUT.csv, OUT.windows.csv, OUT.lines/"
    )
    ap.add_argument("--rows", metavar="FILE.csv", help="the solutions' rows (default OUT.csv)")
    ap.add_argument(
        "--cache", metavar="DIR", help="the finished lines' JSON, for resuming (default OUT.lines)"
    )
    ap.add_argument("--rotor", metavar="FILE.toml", help="rotor file (default: the seed's Table 1)")
    ap.add_argument(
        "--resolution", type=float, default=0.02, metavar="DEG", help="window edges to DEG (0.02)"
    )
    ap.add_argument("--seed-step", type=float, default=0.5, metavar="DEG", help="TSM seeds every DEG (0.5)")
    ap.add_argument(
        "--seed-time",
        type=float,
        metavar="S",
        help="TSM seeds for S simulated s (default: to their verdicts)",
    )
    ap.add_argument(
        "--seed-inertia-factor",
        type=float,
        metavar="F",
        help="TSM seeds by the reduced-inertia transient F x I_P, confirmed with the true I_P "
        "(rotor_fmu.study.Method; 0.1 is about five times cheaper and settles what times out at "
        "120 s; default: the seed's plain TSM)",
    )
    ap.add_argument(
        "--workers",
        type=int,
        default=default_workers(),
        metavar="N",
        help="processes, one line each at a time (default: the usable cores)",
    )
    ap.add_argument("--no-progress", action="store_true")


def one_line(args) -> list[dict]:
    """The line of --alpha-s, --b1, --v, --theta0 (and --a1)."""
    missing = [
        f"--{k.replace('_', '-')}" for k in ("alpha_s", "b1", "v", "theta0") if getattr(args, k) is None
    ]
    if missing:
        raise InputError(f"give --lines, or one line's {', '.join(missing)}")
    try:
        lo, hi = (float(t) for t in args.theta0.split(","))
    except ValueError:
        raise InputError(f"--theta0 {args.theta0!r}: expected FROM,TO (two numbers, deg)") from None
    return [
        {
            "items": "",
            "alpha_s_deg": float(args.alpha_s),
            "b1_deg": float(args.b1),
            "v_fts": float(args.v),
            "a1_deg": float(args.a1),
            "theta0_from_deg": lo,
            "theta0_to_deg": hi,
        }
    ]


def run(args, command: str, name: str = "line_envelopes") -> int:
    """The envelopes of the parsed options; command: the command line recorded in the metadata.
    Errors are RotorFmuError (the caller prints them); Ctrl-C keeps the finished lines (130)."""
    if args.workers < 1:
        raise InputError(f"--workers {args.workers}: give a whole number >= 1")
    if args.seed_time is not None and args.seed_inertia_factor is not None:
        raise InputError("--seed-time and --seed-inertia-factor: give one of them")
    single = any(getattr(args, k) is not None for k in ("alpha_s", "b1", "v", "theta0"))
    if args.lines is not None and single:
        raise InputError("give --lines or one line's --alpha-s, --b1, --v, --theta0, not both")
    if args.lines == "programme":
        lines = programme_lines()
    elif args.lines is not None:
        lines = load_lines(args.lines)
    else:
        lines = one_line(args)
    cfg = load_config(args.rotor)
    out = Path(args.out)
    line_dir = Path(args.cache) if args.cache else out.with_name(out.name + ".lines")
    rows_path = Path(args.rows) if args.rows else out.with_name(out.name + ".csv")
    windows_path = out.with_name(out.name + ".windows.csv")
    meta = {
        "format": "rotor-fmu envelope solutions",
        "lines_file": str(args.lines) if args.lines is not None else None,
        "command": command,
        "rotor_source": cfg.source,
        "resolution_deg": args.resolution,
        "seed_step_deg": args.seed_step,
        "seed_time_s": args.seed_time,
        "seed_method": Method(args.seed_inertia_factor).checked().as_dict(),
        "periodic_sources_sha256": periodic_sources_sha256(),
    }
    line_dir.mkdir(parents=True, exist_ok=True)
    section = section_from_config(cfg)
    meta["airfoil_name"] = section.name
    meta["airfoil_table_sha256"] = section.sha256 or None
    meta["physics"] = physics_record(cfg, section, Method())
    meta["config"] = {"criteria": physics_record(cfg, section, Method())["criteria"]}
    try:
        results = run_lines(
            lines,
            cfg,
            line_dir,
            args.resolution,
            args.seed_step,
            seed_time_s=args.seed_time,
            seed_inertia_factor=args.seed_inertia_factor,
            workers=args.workers,
            progress=not args.no_progress,
        )
    except KeyboardInterrupt:
        n = sum(1 for f in line_dir.glob("*.json"))
        print(
            f"{name}: interrupted; the finished lines are in {line_dir} ({n} files): "
            "run the same command again to resume",
            file=sys.stderr,
        )
        return 130
    all_rows = []
    for res in results:
        all_rows += res["rows"]
    extra = []
    for r in all_rows:
        for k in r:
            if k not in COLUMNS and k not in extra:
                extra.append(k)
    _write_csv(rows_path, COLUMNS + extra, all_rows)
    windows = [w for res in results for w in window_rows(res)]
    _write_csv(windows_path, WINDOW_COLUMNS, windows)
    meta["lines"] = len(results)
    meta["wall_s_lines"] = round(sum(r["wall_s"] for r in results), 1)
    meta["rows"], meta["windows"] = str(rows_path), str(windows_path)
    for p in (rows_path, windows_path):
        p.with_name(p.name + ".meta.json").write_text(json.dumps(meta, indent=1) + "\n")
    for res in results:
        print(res["summary"])
    return 0


def main(argv=None, prog: str = "line_envelopes") -> int:
    """tools/line_envelopes.py: the same options as ``rotor-fmu envelope``."""
    ap = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n")[0])
    add_arguments(ap)
    args = ap.parse_args(argv)
    command = "python tools/line_envelopes.py " + shlex.join(argv if argv is not None else sys.argv[1:])
    try:
        return run(args, command, prog)
    except RotorFmuError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2


def cli_main(args) -> int:
    """``rotor-fmu envelope`` (errors printed by rotor_fmu.cli)."""
    return run(args, "rotor-fmu " + shlex.join(args.argv), "rotor-fmu envelope")
