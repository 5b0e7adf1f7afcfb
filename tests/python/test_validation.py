"""The packaged FMU passes fmpy's validation and holds exactly what belongs in it."""

import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from fmpy import read_model_description
from fmpy.validation import validate_fmu

from isa import platforms, reference


def test_fmpy_finds_no_problem(fmu):
    assert validate_fmu(str(fmu)) == []


def test_archive_holds_only_what_belongs(fmu):
    # Exactly the packaged platforms' libraries (the packager's table), the description, the
    # documentation, the icon and the FMI-LS-REF reference experiment.
    table = platforms.table()
    libraries = platforms.fmi2_library_names(table)
    names = set(zipfile.ZipFile(fmu).namelist())
    required = {"modelDescription.xml", "model.png", "documentation/index.html"} | libraries
    assert required <= names
    reference_files = {f"extra/org.fmi-standard.fmi-ls-ref/{n}" for n in (
        "fmi-ls-manifest.xml", "isa-dynamic.xml", "isa-nominal.ssv", "isa-dynamic-in.csv",
        "isa-dynamic-ref.csv")}
    assert reference_files <= names
    extra = {n for n in names - required - reference_files if not n.startswith("documentation/")}
    assert not extra, extra


def test_generation_time_is_a_commit_time_and_the_entries_carry_it(fmu):
    # Reproducible: the packager stamps the commit's time, not the clock's, on the description
    # and on every zip entry (the archive may come from an earlier commit than HEAD).
    md = read_model_description(str(fmu))
    assert md.author and md.copyright and md.license == "MIT OR Apache-2.0"
    stamp = md.generationDateAndTime
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", stamp), stamp
    entry_times = {info.date_time for info in zipfile.ZipFile(fmu).infolist()}
    *day_and_minute, second = (int(x) for x in re.split(r"[-T:Z]", stamp)[:6])
    # A zip entry's time has a resolution of two seconds.
    assert entry_times == {(*day_and_minute, second - second % 2)}
    commit_times = subprocess.run(["git", "log", "--format=%cd",
                                   "--date=format-local:%Y-%m-%dT%H:%M:%SZ"],
                                  capture_output=True, text=True, env={"TZ": "UTC"},
                                  cwd=Path(__file__).parent).stdout.split()
    assert commit_times, "no git history to check the stamp against (run from a clone)"
    assert stamp in commit_times


def test_interface_is_as_specified(fmu):
    md = read_model_description(str(fmu))
    assert md.fmiVersion == "2.0"
    assert md.coSimulation.modelIdentifier == "StictionValve"
    assert md.modelExchange.modelIdentifier == "StictionValve", "one binary, both interfaces"
    variables = {v.name: v for v in md.modelVariables}
    assert variables["OP"].causality == "input" and variables["OP"].unit == "%"
    assert variables["MV"].causality == "output" and variables["MV"].unit == "%"
    assert variables["stuck"].type == "Boolean" and variables["stuck"].variability == "discrete"
    assert variables["MV"].variability == "discrete", "MV changes only at samples"
    assert variables["Ts"].start == "0.01" and variables["Ts"].unit == "s"
    assert variables["fs"].start == "32.22" and variables["fs"].min == "0"
    assert variables["fd"].start == "26.72"
    model = variables["model"]
    # The FMU's model table and the Python one agree on every code and name.
    choices = dict(pair.split("=") for pair in model.description.split(":")[1].split())
    assert {int(code): name for code, name in choices.items()} == reference.NAMES
    assert (model.type, model.start, model.min, model.max) == ("Integer", "1", "1", "5")
    outputs = {u.variable.name: u.dependencies for u in md.outputs}
    assert outputs == {"MV": [], "stuck": []}, "no direct feedthrough from OP"
    assert md.defaultExperiment.stopTime == "10" and md.defaultExperiment.stepSize == "0.01"


def test_fmutool_finds_it_compliant(fmu):
    # A second checker beside fmpy: fmu-manipulation-toolbox's conformity and semantic checks.
    fmutool = Path(sys.executable).parent / "fmutool"
    result = subprocess.run([str(fmutool), "-input", str(fmu), "-check"],
                            capture_output=True, text=True, check=True)
    output = result.stdout + result.stderr
    assert "compliant with FMI-2.0" in output, output
    assert "No semantic error" in output, output
    assert not [line for line in output.splitlines()
                if line.startswith(("ERROR", "WARNING"))], output


@pytest.mark.parametrize("version", [2, 3])
def test_archive_conventions_of_each_version(fmu, fmu3, version):
    # The icon where each version puts it, the licence texts of license="MIT OR Apache-2.0"
    # in documentation/licenses/, and units related to SI.
    archive = zipfile.ZipFile(fmu if version == 2 else fmu3)
    names = set(archive.namelist())
    icon, elsewhere = (("model.png", "terminalsAndIcons/icon.png") if version == 2
                       else ("terminalsAndIcons/icon.png", "model.png"))
    assert icon in names and elsewhere not in names
    assert archive.read(icon).startswith(b"\x89PNG\r\n\x1a\n")
    root = Path(__file__).resolve().parents[2]
    for name in ("LICENSE-MIT", "LICENSE-APACHE"):
        assert archive.read(f"documentation/licenses/{name}.txt") == (root / name).read_bytes()
    assert b"Apache License" in archive.read("documentation/licenses/LICENSE-APACHE.txt")
    md = read_model_description(str(fmu if version == 2 else fmu3))
    base = {u.name: (u.baseUnit.s, u.baseUnit.factor) for u in md.unitDefinitions}
    assert base == {"s": (1, 1.0), "%": (0, 0.01)}, "s is SI; % of travel is 0.01 of it"


@pytest.mark.parametrize("version", [2, 3])
def test_each_archive_documents_its_own_version(fmu, fmu3, version):
    # The page is made from the variable and platform tables for its version: its type names,
    # FMI 3.0's `time`, and exactly the binary folders the archive has.
    archive = zipfile.ZipFile(fmu if version == 2 else fmu3)
    page = archive.read("documentation/index.html").decode()
    rows = dict(re.findall(r"<tr><td><code>(\w+)</code></td><td>\w+</td><td>(\w+)</td>", page))
    md = read_model_description(str(fmu if version == 2 else fmu3))
    declared = {v.name: v.type for v in md.modelVariables}
    assert rows == declared, (rows, declared)
    assert ("time" in rows) == (version == 3)
    folders = set(re.findall(r"<code>binaries/([\w-]+)</code>", page))
    in_archive = {n.split("/")[1] for n in archive.namelist() if n.startswith("binaries/")}
    table = platforms.table()
    every = ({p["folder"] for p in table["platforms"]}
             | {s["fmi2_folder"] for p in table["platforms"] for s in p["slices"]
                if s.get("fmi2_folder")} if version == 2 else
             {s["fmi3_folder"] for p in table["platforms"] for s in p["slices"]})
    assert folders == every and in_archive <= folders
    assert f"StictionValve (FMI {version}.0)" in page
