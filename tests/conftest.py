"""The test suite's fixtures, in one place: the linear section, the reduced rotors and the FMUs
built once per session.

* The linear section: cl = 5.73 alpha_e, cd = 0.012 (the classical theory's section).
* The reduced rotors: the seed's Table 1 rotor with the linear section, a smaller polar inertia and
  a 1 s steadiness window, t_max 20 s. The polar inertia only sets how fast the rotor speed settles
  (seed sec. 3.0), so a case reaches its verdict in under 20 s of simulated time instead of
  80-120 s. Two inertias are in use: 300 slug ft^2 (the FMU tests) and 200 slug ft^2 (the sweep and
  figure tests, ``polar_inertia_slugft2=200.0``).
* ``reduced_fmu``: the reduced rotor's FMU (I_P = 300), built and extracted once per session;
  ``default_fmu``: the seed rotor's FMU with its NACA 0012 table, built once per session.

Tests marked ``slow`` (more than ~10 s) run in ``make test`` too; deselect them with
``-m "not slow"`` while iterating. Modules that need the section's numbers in formulas import
``LINEAR_SECTION`` from here (``from conftest import LINEAR_SECTION``).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from rotor_fmu.rotor import SEED_ROTOR_FILE, load_config

REPO = Path(__file__).resolve().parent.parent

LINEAR_SECTION = {"table": None, "lift_slope_per_rad": 5.73, "drag": 0.012}
LINEAR_SECTION_TOML = "linear = { lift_slope_per_rad = 5.73, drag = 0.012 }"


def reduced_rotor_text(polar_inertia=300.0, window_s=1.0, t_max_s=20.0) -> str:
    """The seed rotor file with the linear section, polar inertia, steady window and t_max changed."""
    text = SEED_ROTOR_FILE.read_text()
    swaps = {
        'table = "tables/naca0012.c81"': LINEAR_SECTION_TOML,
        "polar_inertia_slugft2 = 2070.0": f"polar_inertia_slugft2 = {polar_inertia}",
        "steady_window_s = 3.0": f"steady_window_s = {window_s}",
        "t_max_s = 120.0": f"t_max_s = {t_max_s}",
    }
    for old, new in swaps.items():
        assert old in text, f"the seed rotor file no longer has {old!r}"
        text = text.replace(old, new)
    return text


def reduced_config(polar_inertia=300.0, window_s=1.0, t_max_s=20.0, **criteria):
    """The reduced rotor as a RotorConfig (equal to loading :func:`reduced_rotor_text`)."""
    return load_config().replace(
        airfoil=LINEAR_SECTION,
        rotor={"polar_inertia_slugft2": polar_inertia},
        criteria={"steady_window_s": window_s, "t_max_s": t_max_s, **criteria},
    )


@pytest.fixture(scope="session")
def linear_section():
    return dict(LINEAR_SECTION)


@pytest.fixture(scope="session")
def linear_cfg():
    """The seed rotor (Table 1, seed criteria) with the linear section."""
    return load_config().replace(airfoil=LINEAR_SECTION)


@pytest.fixture(scope="session")
def reduced_cfg():
    """The reduced rotor, I_P = 300 slug ft^2 (the FMU's test rotor)."""
    return reduced_config()


@pytest.fixture(scope="session")
def reduced_rotor_file(tmp_path_factory):
    """:func:`reduced_rotor_text` (I_P = 300) as a rotor file."""
    path = tmp_path_factory.mktemp("rotor") / "reduced_rotor.toml"
    path.write_text(reduced_rotor_text())
    return path


@pytest.fixture(scope="session")
def cheap(tmp_path_factory):
    """(rotor file, config) of the reduced rotor with I_P = 200 slug ft^2 (sweeps and figures)."""
    path = tmp_path_factory.mktemp("rotor") / "cheap_rotor.toml"
    path.write_text(reduced_rotor_text(polar_inertia=200.0))
    return path, load_config(path)


@pytest.fixture(scope="session")
def cheap_cfg():
    """The reduced rotor with I_P = 200 slug ft^2 as a RotorConfig."""
    return reduced_config(polar_inertia=200.0)


def _built(out_dir, **kwargs):
    fmpy = pytest.importorskip("fmpy")
    pytest.importorskip("pythonfmu")
    from rotor_fmu.fmu.build import build_fmu

    path = build_fmu(out_dir, **kwargs)
    return path, fmpy.read_model_description(str(path)), fmpy.extract(str(path))


@pytest.fixture(scope="session")
def reduced_fmu(tmp_path_factory, reduced_rotor_file):
    """(path, model description, unzip directory) of the reduced rotor's FMU, built once."""
    return _built(tmp_path_factory.mktemp("reduced_fmu"), rotor_file=reduced_rotor_file)


@pytest.fixture(scope="session")
def default_fmu(tmp_path_factory):
    """(path, model description, unzip directory) of the seed rotor's FMU (NACA 0012 table)."""
    if not (REPO / "tables" / "naca0012.c81").is_file():
        pytest.skip("tables/naca0012.c81 not generated")
    return _built(tmp_path_factory.mktemp("default_fmu"), rotor_file=None)


@pytest.fixture(scope="session")
def reduced_native_fmu(tmp_path_factory, reduced_rotor_file):
    """(path, model description, unzip directory) of the reduced rotor's native (C) FMU."""
    fmpy = pytest.importorskip("fmpy")
    fmu_native = pytest.importorskip("rotor_fmu.fmu.native")
    path = fmu_native.build_native_fmu(
        tmp_path_factory.mktemp("reduced_native_fmu"), rotor_file=reduced_rotor_file
    )
    return path, fmpy.read_model_description(str(path)), fmpy.extract(str(path))
