"""What an installed (not editable) package carries: every data file the code reads from its
packages is matched by pyproject.toml's package-data (a file left out works in the repository and
fails after `pip install`: the shipped JSBSim scripts once were), and the airfoil tables the seed's
rotor file names are copied in by setup.py's build_py."""

import subprocess
import tomllib
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def _tracked(folder: str) -> list[Path]:
    out = subprocess.run(["git", "ls-files", folder], cwd=REPO, capture_output=True, text=True, check=True)
    return [REPO / f for f in out.stdout.split()]


def test_every_data_file_of_the_packages_is_package_data():
    cfg = tomllib.loads((REPO / "pyproject.toml").read_text())
    package_data = cfg["tool"]["setuptools"]["package-data"]
    for package, patterns in package_data.items():
        root = REPO / package
        covered = {p for pat in patterns for p in root.glob(pat) if p.is_file()}
        files = [p for p in _tracked(package) if p.suffix != ".py"]
        missing = [str(p.relative_to(REPO)) for p in files if p not in covered]
        assert files and not missing, f"not in [tool.setuptools.package-data] {package}: {missing}"


def test_the_seed_rotor_s_table_is_copied_into_the_built_package():
    """rotor_fmu/data/seed_rotor.toml names tables/naca0012.c81; an installed package finds it by
    name in rotor_fmu/data/, where setup.py's BuildPy copies every tables/*.c81."""
    rotor = tomllib.loads((REPO / "rotor_fmu" / "data" / "seed_rotor.toml").read_text())
    table = Path(rotor["airfoil"]["table"])
    assert table.parent == Path("tables") and (REPO / table).is_file()
    setup = (REPO / "setup.py").read_text()
    assert 'Path("tables").glob("*.c81")' in setup and '"build_py": BuildPy' in setup
    assert "include tables/*.c81" in (REPO / "MANIFEST.in").read_text()
