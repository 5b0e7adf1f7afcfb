"""The packaged FMU passes fmpy's validation and holds exactly what belongs in it."""

import subprocess
import sys
import zipfile
from pathlib import Path

from fmpy import read_model_description
from fmpy.validation import validate_fmu


def test_fmpy_finds_no_problem(fmu):
    assert validate_fmu(str(fmu)) == []


def test_archive_holds_only_what_belongs(fmu):
    names = set(zipfile.ZipFile(fmu).namelist())
    required = {"modelDescription.xml", "binaries/linux64/StictionValve.so"}
    assert required <= names
    allowed_prefixes = ("binaries/linux64/", "documentation/")
    extra = {n for n in names - required if not n.startswith(allowed_prefixes) and n != "model.png"}
    assert not extra, extra


def test_interface_is_as_specified(fmu):
    md = read_model_description(str(fmu))
    assert md.fmiVersion == "2.0"
    assert md.coSimulation.modelIdentifier == "StictionValve"
    assert md.modelExchange is None
    variables = {v.name: v for v in md.modelVariables}
    assert variables["OP"].causality == "input" and variables["OP"].unit == "%"
    assert variables["MV"].causality == "output" and variables["MV"].unit == "%"
    assert variables["stuck"].type == "Boolean" and variables["stuck"].variability == "discrete"
    assert variables["fs"].start == "32.22" and variables["fs"].min == "0"
    assert variables["fd"].start == "26.72"
    model = variables["model"]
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
