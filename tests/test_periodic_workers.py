"""Line envelopes in a process pool (tools/line_envelopes.py --workers): the same rows, windows and
cache as one process, in the lines file's order, and a run started again computes only what is
missing. The reference is the one-process run of the same tool (an independent path: no pool)."""

import csv
import importlib.util
import json
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent

# the slowest of the three first, so that in a pool the others finish before it: the output order
# must still be the file's
LINES = """description = "three short lines of the programme's region"
[[line]]
alpha_s = 5
b1 = -6
v = 500
theta0 = [-8, -9.5]
[[line]]
alpha_s = 2
b1 = -15
v = 700
theta0 = [-12.5, -13.5]
[[line]]
alpha_s = 10
b1 = 0
v = 300
theta0 = [2, 0.5]
"""


@pytest.fixture(scope="module")
def tool():
    spec = importlib.util.spec_from_file_location("line_envelopes", REPO / "tools" / "line_envelopes.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["line_envelopes"] = mod  # the pool's tasks name their function by module
    spec.loader.exec_module(mod)
    return mod


def _table(path: Path) -> list[dict]:
    """A CSV's rows without the timing column (wall_s is how long, not what)."""
    with path.open(newline="") as fh:
        return [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(fh)]


@pytest.fixture(scope="module")
def runs(tool, tmp_path_factory):
    d = tmp_path_factory.mktemp("workers")
    lines = d / "lines.toml"
    lines.write_text(LINES)
    for n in (1, 2):
        assert tool.main(["--lines", str(lines), "--out", str(d / f"w{n}"), "--workers", str(n)]) == 0
    return d, lines


def test_two_workers_give_the_rows_and_windows_of_one(runs):
    d, _ = runs
    one, two = _table(d / "w1.csv"), _table(d / "w2.csv")
    assert one == two and len(one) > 10
    win1, win2 = _table(d / "w1.windows.csv"), _table(d / "w2.windows.csv")
    assert win1 == win2
    # in the file's order, every line with its window
    assert [(float(r["alpha_s_deg"]), float(r["b1_deg"]), float(r["v_fts"])) for r in win2] == [
        (5, -6, 500),
        (2, -15, 700),
        (10, 0, 300),
    ]
    assert all(r["window"] == "1" for r in win2)
    # the cache holds the same results
    for f in (d / "w1.lines").glob("*.json"):
        a, b = json.loads(f.read_text()), json.loads((d / "w2.lines" / f.name).read_text())
        a.pop("wall_s"), b.pop("wall_s")
        assert a == b


def test_a_run_started_again_computes_only_the_missing_line(tool, runs):
    d, lines = runs
    cache = d / "w2.lines"
    files = sorted(cache.glob("*.json"))
    assert len(files) == 3
    files[0].unlink()
    (cache / (files[1].name + ".123.tmp")).write_text("{half a line")  # a worker killed mid-write
    kept = {f.name: f.stat().st_mtime_ns for f in files[1:]}
    assert tool.main(["--lines", str(lines), "--out", str(d / "w2"), "--workers", "2", "--no-progress"]) == 0
    assert {f.name: f.stat().st_mtime_ns for f in files[1:]} == kept
    assert files[0].is_file()
    assert _table(d / "w2.csv") == _table(d / "w1.csv")
    assert _table(d / "w2.windows.csv") == _table(d / "w1.windows.csv")


def test_the_programme_lines_are_the_seed_programme_grid(tool):
    """376 lines whose collectives on the 0.5 deg grid are the 18424 cases of
    sweeps/seed_programme.toml (its header: 2744 + 5 x 4 x 49 x 16)."""
    lines = tool.programme_lines()
    assert len(lines) == 4 * 14 + 5 * 4 * 16
    cases = sum(round((ln["theta0_from_deg"] - ln["theta0_to_deg"]) / 0.5) + 1 for ln in lines)
    assert cases == 18424
    assert len({tool.line_key(ln) for ln in lines}) == len(lines)


def test_bad_worker_count_is_an_input_error(tool, tmp_path, capsys):
    lines = tmp_path / "lines.toml"
    lines.write_text(LINES)
    assert tool.main(["--lines", str(lines), "--out", str(tmp_path / "x"), "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert "--workers 0" in err and "Traceback" not in err


def test_other_seeds_are_computed_afresh_and_recorded(tool, runs, tmp_path):
    """A cached line is reused only for the same seeds: --seed-inertia-factor recomputes it (the
    cache file then holds the factor), and the metadata names the seeds' method."""
    import shutil

    d, lines = runs
    out = tmp_path / "f"
    cache = tmp_path / "f.lines"
    shutil.copytree(d / "w1.lines", cache)  # the plain seeds' lines
    args = ["--lines", str(lines), "--out", str(out), "--cache", str(cache), "--workers", "1"]
    assert tool.main(args + ["--no-progress", "--seed-inertia-factor", "0.1"]) == 0
    recs = [json.loads(f.read_text()) for f in sorted(cache.glob("*.json"))]
    assert len(recs) == 3 and {r["seed_inertia_factor"] for r in recs} == {0.1}
    meta = json.loads((tmp_path / "f.windows.csv.meta.json").read_text())
    assert meta["seed_method"] == {"transient_inertia_factor": 0.1}


def test_a_bad_seed_inertia_factor_is_an_input_error(tool, tmp_path, capsys):
    lines = tmp_path / "lines.toml"
    lines.write_text(LINES)
    args = ["--lines", str(lines), "--out", str(tmp_path / "x"), "--seed-inertia-factor", "2"]
    assert tool.main(args) == 2
    err = capsys.readouterr().err
    assert "transient_inertia_factor = 2" in err and "Traceback" not in err


def test_the_envelope_command_runs_one_line_as_the_api_does(tmp_path, capsys):
    """``rotor-fmu envelope`` with one line's options: the window the API's line_envelope gives,
    in the same files as a lines file gives; bad input is one line and exit status 2."""
    import rotor_fmu.cli
    from rotor_fmu.periodic.envelope import line_envelope

    out = tmp_path / "one"
    args = ["envelope", "--alpha-s", "10", "--b1", "0", "--v", "300", "--theta0=2,0.5", "--out", str(out)]
    assert rotor_fmu.cli.main(args + ["--no-progress", "--workers", "1"]) == 0
    rows = _table(tmp_path / "one.windows.csv")
    env = line_envelope(10.0, 0.0, 300.0, 2.0, 0.5)
    assert [
        (float(r["theta0_lo_deg"]), float(r["theta0_hi_deg"]), r["lo_reason"], r["hi_reason"]) for r in rows
    ] == [(w.theta0_lo_deg, w.theta0_hi_deg, w.lo_reason, w.hi_reason) for w in env.windows]
    meta = json.loads((tmp_path / "one.windows.csv.meta.json").read_text())
    assert meta["lines_file"] is None and meta["lines"] == 1
    assert meta["command"] == "rotor-fmu " + " ".join(args + ["--no-progress", "--workers", "1"])
    capsys.readouterr()
    for bad, said in (
        (["envelope", "--alpha-s", "10", "--out", str(out)], "--b1, --v, --theta0"),
        (["envelope", "--lines", "x.toml", "--v", "300", "--out", str(out)], "not both"),
        (
            ["envelope", "--alpha-s", "1", "--b1", "0", "--v", "300", "--theta0=1", "--out", str(out)],
            "FROM,TO",
        ),
        (
            [
                "envelope",
                "--lines",
                "x.toml",
                "--seed-time",
                "10",
                "--seed-inertia-factor",
                "0.1",
                "--out",
                str(out),
            ],
            "give one of them",
        ),
    ):
        assert rotor_fmu.cli.main(bad) == 2
        err = capsys.readouterr().err
        assert said in err and "Traceback" not in err
