"""The platform table the packager wrote (target/fmu/platforms.json), and the C test master
built and run for each platform that can run here (natively, under Wine, under qemu-user)."""

import json
import os
import struct
import subprocess
import zipfile
from pathlib import Path

from .simulate import FMU, ROOT

TABLE = FMU.parent / "platforms.json"
MASTER_SOURCE = ROOT / "tests" / "platform_master" / "master.c"
PRNG_SHIM_SOURCE = ROOT / "tests" / "platform_master" / "process_prng_shim.c"
WORK = ROOT / "target" / "platform-tests"


def table():
    """The packager's table: platforms, the packaged folders, the FMI functions exported."""
    return json.loads(TABLE.read_text())


def library_name(platform, model_identifier):
    return f"binaries/{platform['folder']}/{model_identifier}.{platform['suffix']}"


def slice_library_names(platform, model_identifier):
    """{FMI 2.0 path: FMI 3.0 folder} of the slices the FMI 2.0 archive also holds alone
    (Apple silicon's `aarch64-darwin`, which FMI 2.0.4 names beside `darwin64`)."""
    return {f"binaries/{s['fmi2_folder']}/{model_identifier}.{platform['suffix']}": s["fmi3_folder"]
            for s in platform["slices"] if s.get("fmi2_folder")}


def fmi2_library_names(table):
    """Every library path of the FMI 2.0 archive for the packaged platforms."""
    by_folder = {p["folder"]: p for p in table["platforms"]}
    names = set()
    for folder in table["packaged"]:
        platform = by_folder[folder]
        names.add(library_name(platform, table["model_identifier"]))
        names |= set(slice_library_names(platform, table["model_identifier"]))
    return names


def extract_library(fmu, platform, model_identifier):
    """The platform's library from the archive, written below target/platform-tests/."""
    folder = WORK / platform["folder"]
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{model_identifier}.{platform['suffix']}"
    path.write_bytes(zipfile.ZipFile(fmu).read(library_name(platform, model_identifier)))
    return path


def extract_fmi3_library(fmu3, platform, model_identifier):
    """The platform's first slice from the FMI 3.0 archive (its platform-tuple folder)."""
    tuple_folder = platform["slices"][0]["fmi3_folder"]
    folder = WORK / "fmi3" / tuple_folder
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{model_identifier}.{platform['suffix']}"
    name = f"binaries/{tuple_folder}/{model_identifier}.{platform['suffix']}"
    path.write_bytes(zipfile.ZipFile(fmu3).read(name))
    return path


def build_master(platform):
    """Compiles the test master for the platform; on Windows with the test-only PRNG shim."""
    folder = WORK / platform["folder"]
    folder.mkdir(parents=True, exist_ok=True)
    windows = platform["suffix"] == "dll"
    master = folder / ("master.exe" if windows else "master")
    cc = platform["test_master_cc"]
    subprocess.run([*cc, "-O2", "-Wall", "-o", str(master), str(MASTER_SOURCE)]
                   + ([] if windows else ["-ldl"]), check=True)
    if windows:
        # Wine 8.0 lacks bcryptprimitives' ProcessPrng, which Rust's std imports: a shim DLL
        # beside the master provides it. It is never part of the FMU.
        subprocess.run([*cc, "-O2", "-shared", "-o", str(folder / "bcryptprimitives.dll"),
                        str(PRNG_SHIM_SOURCE), "-ladvapi32"], check=True)
    return master


def runner_environment():
    env = dict(os.environ)
    # A Wine prefix of the project's own, 64-bit, quiet; the shim DLL before Wine's builtin one.
    env.update(WINEPREFIX=str(ROOT / "target" / "wine"), WINEARCH="win64", WINEDEBUG="-all",
               WINEDLLOVERRIDES="bcryptprimitives=n,b")
    return env


def bits(x):
    return struct.pack(">d", float(x)).hex()


def from_bits(text):
    return struct.unpack(">d", bytes.fromhex(text))[0]


PROBES = ROOT / "target" / "panic-probe"


def build_panic_probes():
    """The packager's test libraries whose fmi2GetStatus panics (never part of an FMU)."""
    subprocess.run(["cargo", "run", "--release", "-q", "-p", "packaging", "--", "--panic-probe"],
                   cwd=ROOT, check=True)


def probe_library(platform, model_identifier):
    """A probe library copied beside the platform's test master (as its FMU library is)."""
    source = PROBES / platform["folder"] / f"{model_identifier}.{platform['suffix']}"
    path = WORK / platform["folder"] / f"probe.{platform['suffix']}"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(source.read_bytes())
    return path


def master_input(names, guid, vrs, step, traces, mode="cs"):
    """The master's stdin: names to resolve, the run's set-up, then (model, fs, fd, ops).
    `mode` is the master's: "cs" (Co-Simulation), "me" (Model Exchange), "cs3" and "me3" (the
    same through the fmi3 functions) or "probe"."""
    lines = [f"{len(names)} {' '.join(names)}",
             f"{mode} "
             f"{guid} {vrs['OP']} {vrs['MV']} {vrs['fs']} {vrs['fd']} {vrs['model']} "
             f"{bits(step)} {len(traces)}"]
    for model, fs, fd, ops in traces:
        lines.append(f"{model} {bits(fs)} {bits(fd)} {len(ops)} " + " ".join(map(bits, ops)))
    return "\n".join(lines) + "\n"


def run_master(platform, master, library, stdin):
    """Runs the master on the library; returns (names that did not resolve, MV bits per trace)."""
    # Wine gets the DLL by a relative name beside the master (a Windows path is not needed).
    argument = library.name if platform["test_runner"][:1] == ["wine"] else str(library)
    def run():
        return subprocess.run([*platform["test_runner"], str(master), argument], input=stdin,
                              capture_output=True, text=True, cwd=master.parent,
                              env=runner_environment(), timeout=900)

    result = run()
    if result.returncode != 0 and not result.stdout and not result.stderr and \
            platform["test_runner"][:1] == ["wine"]:
        # Seen once in a fresh clone: Wine exited 1 without a word from it or from the master
        # (which reports every failure it can see); the same run then passed every time. Once
        # more, so that an emulator hiccup is not taken for the FMU's failure.
        result = run()
    if result.returncode != 0:
        raise RuntimeError(f"{platform['folder']} master failed ({result.returncode}): "
                           f"stdout {result.stdout[-1000:]!r} stderr {result.stderr[-2000:]!r}")
    lines = result.stdout.splitlines()
    missing = [line.split()[1] for line in lines if line.startswith("missing ")]
    traces = [line.split() for line in lines if not line.startswith("missing ")]
    return missing, traces
