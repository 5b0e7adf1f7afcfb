"""numpy is the package's only hard dependency: with an extra's modules missing (blocked in
sys.modules, as if not installed), `simulate` works, and the parts that need the extra say
which in one line (the API: an ImportError; the commands: exit 2)."""

import subprocess
import sys

import pytest

SCRIPT = """
import sys
for name in sys.argv[1].split(","):
    sys.modules[name] = None  # import of it fails as if not installed
import stictionvalve
assert stictionvalve.simulate([50.0, 55.0], 4.0, 3.0)[0][-1] == 52.0
if sys.argv[2] == "api":
    try:
        getattr(stictionvalve, sys.argv[3])
    except ImportError as e:
        print(e)
else:
    from stictionvalve.cli import main
    sys.exit(main(sys.argv[3:]))
"""


def without(modules, *argv, cwd=None):
    return subprocess.run([sys.executable, "-c", SCRIPT, ",".join(modules), *argv],
                          capture_output=True, text=True, timeout=120, cwd=cwd)


@pytest.mark.parametrize("name", ["fit_valve", "fit_loop", "detect"])
def test_the_api_names_the_fit_extra(name):
    result = without(["scipy"], "api", name)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == (f"stictionvalve.{name} needs the [fit] extra (scipy not "
                                     "installed): pip install 'stictionvalve[fit]'")


@pytest.mark.parametrize("modules,argv,message", [
    (["matplotlib"], ["fit", "x.csv", "--op", "a", "--mv", "b"],
     "stictionvalve fit: the command needs the [fit] extra (matplotlib not installed)"),
    (["scipy"], ["detect", "x.csv", "--op", "a", "--pv", "b"],
     "stictionvalve detect: the command needs the [fit] extra (scipy not installed)"),
    (["dask", "distributed"], ["sweep", "--loops", "2", "--seed", "1", "--out", "x"],
     "stictionvalve sweep: the command needs the [sweep] extra (dask, distributed not "
     "installed)"),
    (["fmpy"], ["sweep", "--loops", "2", "--seed", "1", "--out", "x", "--engine", "fmu"],
     "stictionvalve sweep: --engine fmu needs the [fmu] extra (fmpy not installed)"),
])
def test_each_command_names_its_extra(tmp_path, modules, argv, message):
    result = without(modules, "cli", *argv, cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert result.stderr.splitlines() == [f"{message}: pip install 'stictionvalve[" +
                                          message.split("[")[1].split("]")[0] + "]'"]
    assert not (tmp_path / "x").exists(), "nothing written"


def test_the_extras_modules_are_pyprojects():
    # extras.EXTRAS names the import modules of each extra that pyproject.toml declares.
    import tomllib
    from pathlib import Path

    from stictionvalve.extras import EXTRAS

    pyproject = Path(__file__).resolve().parents[2] / "stictionvalve-py" / "pyproject.toml"
    declared = tomllib.loads(pyproject.read_text())["project"]["optional-dependencies"]
    modules = {"dask[distributed]": ("dask", "distributed")}
    for extra, requirements in declared.items():
        if extra == "all":
            assert requirements == ["stictionvalve[fit,sweep,fmu,excel]"]
            continue
        names = [m for r in requirements for m in modules.get(r, (r,))]
        assert tuple(names) == EXTRAS[extra], extra
    assert set(declared) - {"all"} == set(EXTRAS)


def test_an_excel_export_without_openpyxl_names_the_excel_extra(tmp_path):
    (tmp_path / "x.xlsx").write_bytes(b"PK")
    result = without(["openpyxl"], "cli", "detect", "x.xlsx", "--op", "a", "--pv", "b",
                     "--ts", "1", cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert result.stderr.splitlines() == [
        "stictionvalve detect: reading x.xlsx needs the [excel] extra (openpyxl not installed): "
        "pip install 'stictionvalve[excel]'"]
