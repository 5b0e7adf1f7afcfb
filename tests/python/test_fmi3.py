"""The FMI 3.0 FMU (SPEC section 7) through fmpy's FMI 3.0 masters: validation, the archive's
platform folders, and all five models on the 15 ISA cases and the Fig. 5 reversal in
Co-Simulation and in Model Exchange against the plain-Python reference, and equal to the FMI 2.0
FMU's MV bit for bit."""

import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from isa import binaries, platforms, reference, suite
from isa.importers import IMPORTERS3, rust_fmi_steps
from isa.simulate import after_events, run, run_me, sampled_inputs

TOL = 1e-9
TABLE = platforms.table()
TRACES = [(model, test, valve) for model in suite.MODELS for test, valve in suite.cases()] + [
    (model, "reversal", suite.REVERSAL_VALVE) for model in suite.MODELS]
IDS = [f"{suite.MODELS[m]}-{t}-{v.name}" for m, t, v in TRACES]


def signal(test):
    return suite.reversal() if test == "reversal" else suite.TESTS[test]()


def test_fmpy_finds_no_problem(fmu3):
    assert validate_fmu(str(fmu3)) == []


def test_the_description_is_fmi3_with_the_fmi2_variables_and_token(fmu, fmu3):
    md2, md3 = read_model_description(str(fmu)), read_model_description(str(fmu3))
    assert md3.fmiVersion == "3.0"
    assert md3.instantiationToken == md2.guid
    assert md3.coSimulation and md3.modelExchange
    names2 = [(v.name, v.valueReference, v.causality) for v in md2.modelVariables]
    names3 = [(v.name, v.valueReference, v.causality) for v in md3.modelVariables]
    assert names3 == [("time", 0, "independent")] + names2
    types3 = {v.name: v.type for v in md3.modelVariables}
    assert types3 == {"time": "Float64", "OP": "Float64", "MV": "Float64", "stuck": "Boolean",
                      "fs": "Float64", "fd": "Float64", "model": "Int32", "Ts": "Float64"}


def test_each_architecture_has_its_folder_with_the_fmi2_binary(fmu, fmu3):
    # FMI 3.0 platform tuples, one folder per architecture: the same files as FMI 2.0's, and
    # each macOS slice alone (FMI 2.0 joins them into one universal file).
    archive2, archive3 = zipfile.ZipFile(fmu), zipfile.ZipFile(fmu3)
    ident = TABLE["model_identifier"]
    expected = set()
    for platform in TABLE["platforms"]:
        if platform["folder"] not in TABLE["packaged"]:
            continue
        fmi2_bytes = archive2.read(platforms.library_name(platform, ident))
        for slice_ in platform["slices"]:
            name = f"binaries/{slice_['fmi3_folder']}/{ident}.{platform['suffix']}"
            expected.add(name)
            data = archive3.read(name)
            if len(platform["slices"]) == 1:
                assert data == fmi2_bytes, name
            else:
                path = platforms.WORK / "fmi3" / slice_["fmi3_folder"] / f"{ident}.dylib"
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_bytes(data)
                arch = binaries.macho_arch(slice_["triple"])
                assert binaries.macho_archs(path) == [arch], name
                assert binaries.macho_minimum_os(path, arch) == slice_["macos_deployment_target"]
                assert binaries.macho_exports(path, arch) == sorted(TABLE["exports"]), name
                if arch == "arm64":
                    assert binaries.check_adhoc_signature(data)
    libraries = {n for n in archive3.namelist() if n.startswith("binaries/")}
    assert libraries == expected


@pytest.mark.parametrize("model,test,valve", TRACES, ids=IDS)
def test_co_simulation_matches_the_reference_and_fmi2(fmu, fmu3, model, test, valve):
    t, op = signal(test)
    result = run(t, op, valve.fs, valve.fd, model=model, fmu=fmu3)
    expected = np.array(reference.MODELS[model](sampled_inputs(op), valve.fs, valve.fd))
    worst = np.max(np.abs(result["MV"] - expected))
    assert worst < TOL, f"max |MV - reference| = {worst}"
    fmi2 = run(t, op, valve.fs, valve.fd, model=model, fmu=fmu)
    assert np.array_equal(result["MV"], fmi2["MV"])
    assert np.array_equal(result["stuck"], fmi2["stuck"])


@pytest.mark.parametrize("model,test,valve", TRACES, ids=IDS)
def test_model_exchange_matches_the_reference_and_fmi2(fmu, fmu3, model, test, valve):
    t, op = signal(test)
    result = run_me(t, op, valve, model, ts=suite.STEP, fmu=fmu3)
    expected = np.array(reference.MODELS[model](op, valve.fs, valve.fd))
    mv = after_events(result, suite.STEP, len(op))
    worst = np.max(np.abs(mv - expected))
    assert worst < TOL, f"max |MV - reference| = {worst}"
    fmi2 = run_me(t, op, valve, model, ts=suite.STEP, fmu=fmu)
    assert np.array_equal(result["MV"], fmi2["MV"])


@pytest.mark.parametrize("importer", sorted(IMPORTERS3))
@pytest.mark.parametrize("model", sorted(suite.MODELS), ids=lambda m: suite.MODELS[m])
def test_fmi3_importer_gives_the_reference_mv(fmu3, importer, model):
    # fmpy's FMU3Slave, Ecos (its FMI 3.0 loader) and the rust-fmi crate's FMI 3.0 importer,
    # step by step, on the dynamic and baseline tests with every valve.
    for test in ("dynamic", "baseline"):
        _, op = suite.TESTS[test]()
        for valve in suite.VALVES:
            expected = np.array(reference.MODELS[model](np.r_[op[:1], op], valve.fs,
                                                        valve.fd))[1:]
            mv = IMPORTERS3[importer](op, valve.fs, valve.fd, model, fmu=fmu3)
            assert len(mv) == len(expected), f"{test}/{valve.name}"
            worst = np.max(np.abs(mv - expected))
            assert worst < TOL, f"{test}/{valve.name}: max |MV - reference| = {worst}"
            if test == "dynamic" and valve.name == "nominal":
                assert np.ptp(mv) > 50, "the valve moves"


@pytest.mark.parametrize("model", sorted(suite.MODELS), ids=lambda m: suite.MODELS[m])
def test_rust_fmi_model_exchange_gives_the_reference_mv(fmu3, model):
    _, op = suite.TESTS["dynamic"]()
    valve = suite.VALVE_BY_NAME["nominal"]
    mv = rust_fmi_steps(op, valve.fs, valve.fd, model, fmu=fmu3, model_exchange=True, fmi3=True)
    expected = np.array(reference.MODELS[model](op, valve.fs, valve.fd))
    assert np.max(np.abs(mv - expected)) < TOL


def test_the_fmi2_archive_holds_apple_silicon_alone_as_fmi2_0_4_names_it(fmu, fmu3):
    # FMI 2.0.4 reads darwin64 as 64-bit x86 and names aarch64-darwin for Apple silicon: the
    # FMI 2.0 archive holds the arm64 slice there too, the very file of FMI 3.0's folder.
    archive2, archive3 = zipfile.ZipFile(fmu), zipfile.ZipFile(fmu3)
    ident = TABLE["model_identifier"]
    checked = 0
    for platform in TABLE["platforms"]:
        if platform["folder"] not in TABLE["packaged"]:
            continue
        for name, fmi3_folder in platforms.slice_library_names(platform, ident).items():
            data = archive2.read(name)
            assert data == archive3.read(f"binaries/{fmi3_folder}/{ident}.{platform['suffix']}")
            assert binaries.check_adhoc_signature(data)
            checked += 1
    if "darwin64" in TABLE["packaged"]:
        assert checked == 1, "aarch64-darwin beside darwin64"


def test_the_terminals_file_follows_the_schema_and_names_the_connectors(fmu3):
    import os

    import fmpy
    from lxml import etree

    schema_path = os.path.join(os.path.dirname(fmpy.__file__), "schema", "fmi3",
                               "fmi3TerminalsAndIcons.xsd")
    schema = etree.XMLSchema(etree.parse(schema_path))
    with zipfile.ZipFile(fmu3) as z:
        document = etree.fromstring(z.read("terminalsAndIcons/terminalsAndIcons.xml"))
    assert schema.validate(document), schema.error_log
    md = read_model_description(str(fmu3))
    connectors = {v.name for v in md.modelVariables if v.causality in ("input", "output")}
    members = {m.get("variableName") for m in document.iter("TerminalMemberVariable")}
    assert members == connectors == {"OP", "MV", "stuck"}
