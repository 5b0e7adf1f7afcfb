"""Every binary in the archive (SPEC section 5), checked where it can run and inspected where it
cannot: the C test master, built for each platform that runs here (natively, under Wine, under
qemu-user), runs all five models on the 15 ISA cases and the Fig. 5 reversal, through
Co-Simulation and through Model Exchange's event loop, and must give the Python reference's MV,
and bit for bit the native binary's; every binary exports exactly the FMI
functions; the Linux ones need no glibc newer than their floor; the Windows DLL needs no MinGW
runtime; the macOS file holds both slices with their minimum versions and a valid arm64
ad-hoc signature."""

import shutil
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

from isa import binaries, platforms, reference, suite

TABLE = platforms.table()
PLATFORMS = {p["folder"]: p for p in TABLE["platforms"]}
RUNNABLE = [f for f, p in PLATFORMS.items() if p["test_master_cc"]]
NATIVE = next(f for f in RUNNABLE if not PLATFORMS[f]["test_runner"])
TOL = 1e-9
TRACES = [(model, test, valve) for model in suite.MODELS for test, valve in suite.cases()] + [
    (model, "reversal", suite.REVERSAL_VALVE) for model in suite.MODELS]


def packaged(folder):
    if folder not in TABLE["packaged"]:
        pytest.skip(f"{folder} not packaged (STICTION_PLATFORMS={','.join(TABLE['packaged'])})")
    return PLATFORMS[folder]


def signal(test):
    return suite.reversal() if test == "reversal" else suite.TESTS[test]()


@pytest.fixture(scope="module")
def library(fmu):
    def extract(folder):
        return platforms.extract_library(fmu, packaged(folder), TABLE["model_identifier"])
    return extract


def run_all(fmu, library, mode):
    """MV bits of the 80 traces on each runnable platform through the master in `mode`."""
    md = read_model_description(str(fmu))
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    traces = [(model, valve.fs, valve.fd, signal(test)[1]) for model, test, valve in TRACES]
    stdin = platforms.master_input(TABLE["exports"], md.guid, vrs, suite.STEP, traces,
                                   mode)
    runs = {}
    for folder in RUNNABLE:
        if folder not in TABLE["packaged"]:
            continue
        platform = PLATFORMS[folder]
        master = platforms.build_master(platform)
        runs[folder] = platforms.run_master(platform, master, library(folder), stdin)
    return runs


@pytest.fixture(scope="module")
def fmi3_runs(fmu, fmu3):
    """The 80 traces through the fmi3 functions of the FMI 3.0 archive's binaries, CS and ME."""
    def library3(folder):
        return platforms.extract_fmi3_library(fmu3, packaged(folder), TABLE["model_identifier"])
    return {mode: run_all(fmu, library3, mode) for mode in ("cs3", "me3")}


@pytest.fixture(scope="module")
def master_runs(fmu, library):
    """MV bits of the 80 traces on each runnable platform, Co-Simulation, computed once."""
    return run_all(fmu, library, "cs")


@pytest.fixture(scope="module")
def me_runs(fmu, library):
    """The same through Model Exchange's event loop (the default Ts = h = 0.01 s)."""
    return run_all(fmu, library, "me")


def test_every_platform_of_the_table_is_packaged_and_checked():
    # A partial archive (STICTION_PLATFORMS) skips here, and the test command fails on a skip.
    missing = sorted(set(PLATFORMS) - set(TABLE["packaged"]))
    if missing:
        pytest.skip(f"not packaged: {', '.join(missing)}")
    # Each platform is either run here (natively, under Wine, under qemu) or, for macOS, only
    # inspected (exports, slices, minimum versions, signature) by the tests below.
    assert set(RUNNABLE) | set(MACOS) == set(PLATFORMS)
    assert NATIVE in RUNNABLE and any(PLATFORMS[f]["test_runner"][:1] == ["wine"] for f in RUNNABLE)
    assert any(PLATFORMS[f]["test_runner"][:1] == ["qemu-aarch64"] for f in RUNNABLE)


def test_archive_holds_one_library_per_packaged_platform(fmu):
    names = set(zipfile.ZipFile(fmu).namelist())
    binaries_in = {n for n in names if n.startswith("binaries/")}
    expected = platforms.fmi2_library_names(TABLE)
    assert binaries_in == expected


@pytest.mark.parametrize("folder", RUNNABLE)
def test_master_resolves_every_fmi_function(master_runs, folder):
    packaged(folder)
    missing, _ = master_runs[folder]
    assert missing == []


def assert_reference(runs, model_exchange):
    """Each trace's MV against the reference: in Co-Simulation mv[k] answers op[k] (the
    reference's element 0 is the rest before the first sample); in Model Exchange event k
    answers op[k] and element 0 is the rest at OP(0)."""
    assert len(runs) == len(TRACES)
    for (model, test, valve), mv_bits in zip(TRACES, runs):
        _, op = signal(test)
        ops = op if model_exchange else np.r_[op[:1], op]
        expected = np.array(reference.MODELS[model](ops, valve.fs, valve.fd))
        expected = expected if model_exchange else expected[1:]
        mv = np.array([platforms.from_bits(b) for b in mv_bits])
        assert len(mv) == len(expected), f"{suite.MODELS[model]} {test}/{valve.name}"
        worst = np.max(np.abs(mv - expected))
        assert worst < TOL, f"{suite.MODELS[model]} {test}/{valve.name}: {worst}"
    assert max(np.ptp([platforms.from_bits(b) for b in run]) for run in runs) > 50.0


@pytest.mark.parametrize("folder", RUNNABLE)
def test_master_gives_the_reference_mv(master_runs, folder):
    packaged(folder)
    assert_reference(master_runs[folder][1], model_exchange=False)


@pytest.mark.parametrize("folder", [f for f in RUNNABLE if PLATFORMS[f]["test_runner"]])
def test_mv_is_bit_for_bit_that_of_the_native_binary(master_runs, me_runs, folder):
    packaged(folder)
    packaged(NATIVE)
    assert master_runs[folder][1] == master_runs[NATIVE][1]
    assert me_runs[folder][1] == me_runs[NATIVE][1]


@pytest.mark.parametrize("folder", RUNNABLE)
def test_model_exchange_gives_the_reference_mv(me_runs, folder):
    packaged(folder)
    assert_reference(me_runs[folder][1], model_exchange=True)


@pytest.mark.parametrize("folder", RUNNABLE)
def test_fmi3_gives_the_fmi2_mv_bit_for_bit_on_every_platform(master_runs, me_runs, fmi3_runs,
                                                             folder):
    # Natively, under Wine and under qemu: FMI 3.0's Co-Simulation steps and Model Exchange
    # events give FMI 2.0's MV bits, which are the reference's (the tests above).
    packaged(folder)
    assert fmi3_runs["cs3"][folder][1] == master_runs[folder][1]
    assert fmi3_runs["me3"][folder][1] == me_runs[folder][1]


@pytest.fixture(scope="module")
def probes():
    platforms.build_panic_probes()


@pytest.mark.parametrize("folder", RUNNABLE)
def test_a_panic_inside_the_fmu_becomes_fmi2_fatal(fmu, probes, folder):
    # Each platform's unwinder (zig's libunwind on glibc 2.17, MinGW's on Windows) must carry a
    # Rust panic to the FMU's guard: fmi2Fatal, the instance refused afterwards, the host alive.
    platform = packaged(folder)
    md = read_model_description(str(fmu))
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    master = platforms.build_master(platform)
    library = platforms.probe_library(platform, TABLE["model_identifier"])
    stdin = platforms.master_input([], md.guid, vrs, suite.STEP, [], mode="probe")
    _, lines = platforms.run_master(platform, master, library, stdin)
    assert lines == [["probe", "4", "3"]], lines


@pytest.mark.parametrize("folder", sorted(PLATFORMS))
def test_no_panic_probe_is_shipped(library, folder):
    packaged(folder)
    assert b"panic probe" not in library(folder).read_bytes()


@pytest.mark.parametrize("folder", sorted(PLATFORMS))
def test_binary_exports_exactly_the_fmi_functions(library, folder):
    platform = packaged(folder)
    path = library(folder)
    expected = sorted(TABLE["exports"])
    match binaries.kind(path):
        case "elf":
            assert binaries.elf_exports(path) == expected
        case "pe":
            assert binaries.pe_exports(path) == expected
        case "macho":
            for slice_ in platform["slices"]:
                arch = binaries.macho_arch(slice_["triple"])
                assert binaries.macho_exports(path, arch) == expected, arch


GLIBC = sorted((f, s["glibc_floor"]) for f, p in PLATFORMS.items() for s in p["slices"]
               if s["glibc_floor"])


@pytest.mark.parametrize("folder,glibc", GLIBC)
def test_linux_binary_needs_no_glibc_newer_than_its_floor(library, folder, glibc):
    packaged(folder)
    floor = tuple(map(int, glibc.split(".")))
    versions = binaries.elf_glibc_versions(library(folder))
    assert versions, "no versioned glibc symbol found: the check would be vacuous"
    assert max(versions) <= floor, versions


@pytest.mark.parametrize("folder", sorted(f for f, p in PLATFORMS.items() if p["suffix"] == "dll"))
def test_windows_dll_needs_only_system_dlls(library, folder):
    packaged(folder)
    imports = binaries.pe_imports(library(folder))
    mingw_runtime = [d for d in imports if d.startswith(("libgcc", "libwinpthread", "libstdc++"))]
    assert imports and not mingw_runtime, imports


MACOS = sorted(f for f, p in PLATFORMS.items() if p["suffix"] == "dylib")


@pytest.mark.parametrize("folder", MACOS)
def test_macos_file_holds_every_slice_with_its_minimum_os(library, folder):
    platform = packaged(folder)
    path = library(folder)
    wanted = {binaries.macho_arch(s["triple"]): s["macos_deployment_target"]
              for s in platform["slices"]}
    assert binaries.macho_archs(path) == sorted(wanted)
    for arch, version in wanted.items():
        assert binaries.macho_minimum_os(path, arch) == version, arch


@pytest.mark.parametrize("folder", MACOS)
def test_macos_arm64_slice_has_a_valid_adhoc_signature(library, folder):
    packaged(folder)
    path = library(folder)
    checked = binaries.check_adhoc_signature(binaries.arm64_slice(path.read_bytes()))
    assert checked
    # A second, independent verifier: the apple-codesign crate's rcodesign (installed by the
    # test set-up). It checks every code digest; the one problem it must report is the missing
    # certificate (CMS) blob, which an ad-hoc signature does not have by definition.
    rcodesign = shutil.which("rcodesign")
    if not rcodesign:
        pytest.fail("rcodesign is missing: scripts/setup.sh --for-tests installs it")
    thin = path.with_suffix(".arm64")
    subprocess.run([binaries.tool("llvm-lipo"), str(path), "-thin", "arm64", "-output",
                    str(thin)], check=True)
    result = subprocess.run([rcodesign, "verify", str(thin)], capture_output=True, text=True)
    problems = [line for line in (result.stdout + result.stderr).splitlines()
                if line and not line.startswith(("(the verify command", "Error: problems"))]
    assert problems == ["no cryptographic signature present"], problems


def test_adhoc_signature_check_catches_a_changed_page(library):
    # The checker above must be able to fail: flip one byte of code in a copy.
    if not MACOS:
        pytest.skip("no macOS platform in the table")
    thin = bytearray(binaries.arm64_slice(library(packaged(MACOS[0])["folder"]).read_bytes()))
    thin[0x4000] ^= 0xFF
    with pytest.raises(AssertionError, match="does not match its hash"):
        binaries.check_adhoc_signature(bytes(thin))
