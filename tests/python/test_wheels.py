"""The wheels of scripts/wheels.sh (target/wheels/), one per desk: their tags and files, their
metadata, each binary's format, exports and floor (glibc 2.17; macOS slices, minimum OS and
ad-hoc signature; Windows' python3.dll), the FMUs inside them, the x86_64 Linux wheel
installed with plain pip into a fresh venv outside the repository and tried there, and the
aarch64 one run under qemu by Debian's arm64 Python (scripts/arm64-python.sh). The macOS and
Windows wheels are inspected, not run: no Python for them runs here."""

import base64
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import numpy as np
import pytest

from isa import binaries, reference
from isa.simulate import FMU, FMU3, sampled_inputs

ROOT = Path(__file__).resolve().parents[2]
WHEELS = ROOT / "target" / "wheels"
PREFIX = "stictionvalve-0.1.0-cp39-abi3-"
# tag -> (the extension module's name in the wheel, what the binary must be)
EXPECTED = {
    "manylinux_2_17_x86_64.manylinux2014_x86_64": ("_native.abi3.so", "x86_64"),
    "manylinux_2_17_aarch64.manylinux2014_aarch64": ("_native.abi3.so", "aarch64"),
    "macosx_10_12_x86_64.macosx_11_0_arm64.macosx_10_12_universal2": ("_native.abi3.so",
                                                                       "universal2"),
    "win_amd64": ("_native.pyd", "x86_64"),
}


@pytest.fixture(scope="module")
def wheels():
    if not WHEELS.is_dir():
        pytest.fail(f"{WHEELS} is missing: run `bash scripts/wheels.sh` first")
    found = {p.name.removeprefix(PREFIX).removesuffix(".whl"): p for p in WHEELS.glob("*.whl")}
    # The project's own `pip install ./stictionvalve-py` leaves its local build here too (maturin's
    # PEP 517 backend writes to target/wheels): a linux_x86_64 tag, which no index takes.
    found.pop("linux_x86_64", None)
    assert sorted(found) == sorted(EXPECTED), f"wheels found: {sorted(found)}"
    return found


def metadata(wheel):
    with zipfile.ZipFile(wheel) as z:
        text = z.read("stictionvalve-0.1.0.dist-info/METADATA").decode()
    fields = {}
    for line in text.split("\n\n", 1)[0].splitlines():
        key, _, value = line.partition(": ")
        fields.setdefault(key, []).append(value)
    return fields


@pytest.mark.parametrize("tag", sorted(EXPECTED))
def test_each_wheel_holds_the_package_its_binary_and_both_fmus(wheels, tag):
    module, _ = EXPECTED[tag]
    with zipfile.ZipFile(wheels[tag]) as z:
        names = set(z.namelist())
        for name in ["stictionvalve/__init__.py", "stictionvalve/fmus.py", f"stictionvalve/{module}",
                     "stictionvalve/detection/__init__.py", "stictionvalve/dataset/sweep.py",
                     "stictionvalve-0.1.0.dist-info/licenses/LICENSE-MIT",
                     "stictionvalve-0.1.0.dist-info/licenses/LICENSE-APACHE",
                     "stictionvalve-0.1.0.dist-info/entry_points.txt"]:
            assert name in names, name
        # The very archives the packager wrote.
        assert z.read("stictionvalve/fmus/fmi2/StictionValve.fmu") == FMU.read_bytes()
        assert z.read("stictionvalve/fmus/fmi3/StictionValve.fmu") == FMU3.read_bytes()
        wheel_file = z.read("stictionvalve-0.1.0.dist-info/WHEEL").decode()
        assert "Root-Is-Purelib: false" in wheel_file
        # A Tag line may hold a compressed set (platforms joined by dots), as the file name does.
        tags = {f"cp39-abi3-{platform}"
                for line in wheel_file.splitlines() if line.startswith("Tag: cp39-abi3-")
                for platform in line.removeprefix("Tag: cp39-abi3-").split(".")}
        assert tags == {f"cp39-abi3-{t}" for t in tag.split(".")}
        # Every file's hash and size as RECORD has them (what pip checks on install).
        record = z.read("stictionvalve-0.1.0.dist-info/RECORD").decode().splitlines()
        for line in record:
            path, digest, size = line.rsplit(",", 2)
            if not digest:
                continue
            data = z.read(path)
            algorithm, _, expected = digest.partition("=")
            actual = base64.urlsafe_b64encode(hashlib.new(algorithm, data).digest())
            assert actual.rstrip(b"=").decode() == expected and int(size) == len(data), path
        assert "stictionvalve=stictionvalve.cli:main" in z.read(
            "stictionvalve-0.1.0.dist-info/entry_points.txt").decode()


def test_the_metadata_is_complete(wheels):
    fields = metadata(wheels["win_amd64"])
    assert fields["Name"] == ["stictionvalve"]
    assert fields["License"] == ["MIT OR Apache-2.0"]
    assert sorted(fields["License-File"]) == ["LICENSE-APACHE", "LICENSE-MIT"]
    assert fields["Requires-Python"] == [">=3.9"]
    assert sorted(fields["Provides-Extra"]) == ["all", "excel", "fit", "fmu", "sweep"]
    assert "numpy" in fields["Requires-Dist"]
    assert "fmpy ; extra == 'fmu'" in fields["Requires-Dist"]
    assert any("MIT License" in c for c in fields["Classifier"])
    assert fields["Description-Content-Type"][0].startswith("text/markdown")
    # Every wheel says the same.
    for wheel in wheels.values():
        assert metadata(wheel) == fields


def extracted(wheel, name, folder):
    with zipfile.ZipFile(wheel) as z:
        z.extract(f"stictionvalve/{name}", folder)
    return Path(folder) / "stictionvalve" / name


@pytest.mark.parametrize("tag", [t for t in EXPECTED if t.startswith("manylinux")])
def test_the_linux_wheels_need_glibc_2_17_at_most(wheels, tag, tmp_path):
    module, machine = EXPECTED[tag]
    binary = extracted(wheels[tag], module, tmp_path)
    header = binary.read_bytes()[:20]
    assert header[:4] == b"\x7fELF"
    assert int.from_bytes(header[18:20], "little") == {"x86_64": 62, "aarch64": 183}[machine]
    needed = binaries.elf_glibc_versions(binary)
    assert needed and max(needed) <= (2, 17), needed
    assert "PyInit__native" in binaries.elf_exports(binary)


def test_the_macos_wheel_is_universal_signed_and_declares_its_minimum(wheels, tmp_path):
    tag = "macosx_10_12_x86_64.macosx_11_0_arm64.macosx_10_12_universal2"
    binary = extracted(wheels[tag], EXPECTED[tag][0], tmp_path)
    assert binaries.macho_archs(binary) == ["arm64", "x86_64"]
    assert binaries.macho_minimum_os(binary, "x86_64") == "10.12"
    assert binaries.macho_minimum_os(binary, "arm64") == "11.0"
    for arch in ("x86_64", "arm64"):
        assert "PyInit__native" in binaries.macho_exports(binary, arch)
    # Apple silicon loads nothing unsigned: the arm64 slice carries a valid ad-hoc signature.
    binaries.check_adhoc_signature(binaries.arm64_slice(binary.read_bytes()))


def test_the_windows_wheel_links_the_stable_abi(wheels, tmp_path):
    binary = extracted(wheels["win_amd64"], "_native.pyd", tmp_path)
    assert binaries.kind(binary) == "pe"
    assert "PyInit__native" in binaries.pe_exports(binary)
    imports = binaries.pe_imports(binary)
    # python3.dll, the stable ABI every CPython >= 3.9 on Windows has; no python3X.dll.
    assert "python3.dll" in imports
    assert not [i for i in imports if i.startswith("python3") and i != "python3.dll"], imports


@pytest.fixture(scope="module")
def installed(wheels):
    """The x86_64 wheel with its fit and fmu extras, installed by plain pip into a fresh venv
    in a temporary folder (no repository on its path), and the smoke script's answers."""
    with tempfile.TemporaryDirectory(prefix="stictionvalve-wheel-") as folder:
        venv = Path(folder) / "venv"
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
        python = venv / "bin" / "python"
        wheel = wheels["manylinux_2_17_x86_64.manylinux2014_x86_64"]
        subprocess.run([str(python), "-m", "pip", "install", "-q", "--disable-pip-version-check",
                        f"{wheel}[fit,fmu]"], check=True, cwd=folder)
        smoke = Path(__file__).parent / "wheel" / "smoke.py"
        out = subprocess.run([str(python), str(smoke)], check=True, capture_output=True,
                             text=True, cwd=folder, env={"PATH": str(venv / "bin")})
        yield json.loads(out.stdout), folder


def test_the_installed_wheel_runs_from_the_fresh_venv(installed):
    answers, folder = installed
    assert answers["module"].startswith(folder), answers["module"]


def test_the_installed_wheel_simulates_as_the_reference(installed):
    answers, _ = installed
    op = np.array(answers["op"])
    expected = reference.revised(op, 4.0, 3.0)
    assert np.array_equal(np.array(answers["mv"]), np.array(expected))


def test_the_fmus_in_the_wheel_run_in_fmpy_as_the_reference(installed):
    answers, _ = installed
    op = np.array(answers["op"])
    expected = np.array(reference.revised(sampled_inputs(op), 4.0, 3.0))
    for version in ("2", "3"):
        assert np.array_equal(np.array(answers["fmu_mv"][version]), expected), version


def test_the_installed_wheel_detects(installed):
    answers, _ = installed
    found = answers["detect"]
    assert found["stiction"] in (True, False, None)
    assert {"score", "reason", "methods", "quality"} <= set(found)


ARM64_PYTHON = ROOT / "target" / "arm64-python" / "root"


def test_the_aarch64_wheel_runs_under_qemu_as_the_reference(wheels, tmp_path):
    python = ARM64_PYTHON / "usr" / "bin" / "python3.11"
    if not python.exists():
        pytest.fail(f"{python} is missing: run `bash scripts/arm64-python.sh` first")
    wheel = wheels["manylinux_2_17_aarch64.manylinux2014_aarch64"]
    site = tmp_path / "site"
    # pip of this machine installs the aarch64 wheels (ours and numpy's) for that Python.
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--disable-pip-version-check",
                    "--target", str(site), "--platform", "manylinux2014_aarch64",
                    "--python-version", "3.11", "--implementation", "cp",
                    "--only-binary=:all:", str(wheel)], check=True)
    script = ("import json, platform, numpy as np, stictionvalve\n"
              "op = 50 + 8 * np.sin(np.arange(300) / 20)\n"
              "mv, stuck = stictionvalve.simulate(op, fs=4.0, fd=3.0)\n"
              "print(json.dumps({'machine': platform.machine(), 'op': op.tolist(),"
              " 'mv': mv.tolist(), 'fmu': stictionvalve.fmu_path(3)}))\n")
    env = {"QEMU_LD_PREFIX": str(ARM64_PYTHON), "PYTHONPATH": str(site),
           "PATH": os.environ["PATH"]}
    out = subprocess.run(["qemu-aarch64", str(python), "-c", script], check=True,
                         capture_output=True, text=True, env=env, cwd=tmp_path)
    answers = json.loads(out.stdout)
    assert answers["machine"] == "aarch64"
    assert answers["mv"] == list(reference.revised(np.array(answers["op"]), 4.0, 3.0))
    assert Path(answers["fmu"]).read_bytes() == FMU3.read_bytes()
