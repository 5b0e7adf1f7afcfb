"""The FMI-LS-REF reference results in both archives (extra/org.fmi-standard.fmi-ls-ref/): the
manifest and every file it names, the stimuli against the documented ISA dynamic test, the
reference results against the plain-Python transcription of the revised model, and the
experiment re-run in fmpy from the archive's own files, to the last bit."""

import csv
import io
import posixpath
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu

from isa import reference, suite
from isa.simulate import sampled_inputs

FOLDER = "extra/org.fmi-standard.fmi-ls-ref"
LS = "{http://fmi-standard.org/fmi-ls-manifest}"
SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"


@pytest.fixture(params=["fmi2", "fmi3"])
def archive(request, fmu, fmu3):
    return {"fmi2": fmu, "fmi3": fmu3}[request.param]


def read(archive, path):
    with zipfile.ZipFile(archive) as z:
        return z.read(path).decode()


def table(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]])


def experiment(archive):
    """The experiment's settings, parameters, stimuli and results, from the archive alone."""
    root = ET.fromstring(read(archive, f"{FOLDER}/isa-dynamic.xml"))
    (run,) = root.findall("Experiment")
    source = {child.tag: child.get("source") for child in run}
    ssv = ET.fromstring(read(archive, f"{FOLDER}/{source['Parameters']}"))
    parameters = {}
    for parameter in ssv.iter(f"{SSV}Parameter"):
        (value,) = list(parameter)
        cast = int if value.tag == f"{SSV}Integer" else float
        parameters[parameter.get("name")] = cast(value.get("value"))
    stimuli = table(read(archive, f"{FOLDER}/{source['Stimuli']}"))
    results = table(read(archive, f"{FOLDER}/{source['References']}"))
    times = {key: float(run.get(key)) for key in ("startTime", "stopTime", "stepSize")}
    return times, parameters, stimuli, results


def test_the_manifest_names_the_standard_and_files_that_are_there(archive):
    root = ET.fromstring(read(archive, f"{FOLDER}/fmi-ls-manifest.xml"))
    assert root.tag == "fmiReferences"
    assert root.get(f"{LS}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    assert root.get(f"{LS}fmi-ls-version") == "1.0.0-alpha.1"
    related = root.findall("Related")
    roles = {r.get("role") for r in related}
    assert {"experiment/smoke-test", "parameter", "result"} <= roles
    with zipfile.ZipFile(archive) as z:
        names = set(z.namelist())
    for r in related:
        path = posixpath.normpath(posixpath.join(FOLDER, r.get("source")))
        assert path in names, path
        assert r.get("type") and r.get("description")


def test_the_stimuli_are_the_documented_isa_dynamic_test(archive):
    times, parameters, (header, stimuli), _ = experiment(archive)
    assert header == ["time", "OP"]
    t, op = suite.dynamic()
    assert np.array_equal(stimuli[:, 0], t) and np.array_equal(stimuli[:, 1], op)
    assert (times["startTime"], times["stopTime"], times["stepSize"]) == (0.0, 10.0, suite.STEP)
    nominal = suite.VALVE_BY_NAME["nominal"]
    assert parameters == {"fs": nominal.fs, "fd": nominal.fd, "model": 1}


def test_the_reference_results_are_the_published_model(archive):
    _, parameters, (_, stimuli), (header, results) = experiment(archive)
    assert header == ["time", "MV", "stuck"]
    mv, stuck = reference.TRACES[1](sampled_inputs(stimuli[:, 1]), parameters["fs"],
                                    parameters["fd"])
    assert np.array_equal(results[:, 0], stimuli[:, 0])
    assert np.array_equal(results[:, 1], np.array(mv))
    assert np.array_equal(results[:, 2].astype(bool), np.array(stuck))


def test_fmpy_reproduces_the_reference_results_from_the_archive_alone(archive):
    times, parameters, (_, stimuli), (_, results) = experiment(archive)
    signal = np.array([tuple(row) for row in stimuli], dtype=[("time", float), ("OP", float)])
    run = simulate_fmu(str(archive), start_time=times["startTime"], stop_time=times["stopTime"],
                       output_interval=times["stepSize"], input=signal, start_values=parameters,
                       output=["MV", "stuck"])
    assert np.array_equal(run["time"], results[:, 0])
    assert np.array_equal(run["MV"], results[:, 1])
    assert np.array_equal(run["stuck"], results[:, 2].astype(bool))
