"""The two FMUs a wheel carries (FMI 2.0 and FMI 3.0, every platform's binary in each), so that
after a plain `pip install stictionvalve`:

    import fmpy, stictionvalve
    fmpy.simulate_fmu(stictionvalve.fmu_path(), stop_time=10.0, output_interval=0.01)

`scripts/wheels.sh` copies them in from the packager's `target/fmu/`. An install from the
source tree carries none, and says so.
"""

from pathlib import Path

FOLDER = Path(__file__).resolve().parent / "fmus"
VERSIONS = (2, 3)


def fmu_path(fmi_version=2):
    """The path of the packaged StictionValve.fmu for FMI 2.0 (the default) or FMI 3.0."""
    if fmi_version not in VERSIONS:
        raise ValueError(f"fmi_version must be 2 or 3, not {fmi_version!r}")
    path = FOLDER / f"fmi{fmi_version}" / "StictionValve.fmu"
    if not path.is_file():
        raise FileNotFoundError(
            f"this install of stictionvalve carries no FMUs ({path} is missing): a wheel "
            "built by scripts/wheels.sh has them; in a clone, `cargo run --release -p "
            "packaging` writes them to target/fmu/")
    return str(path)
