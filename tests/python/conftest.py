import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))

from isa.simulate import FMU, FMU3  # noqa: E402


@pytest.fixture(scope="session")
def fmu():
    if not FMU.exists():
        pytest.fail(f"{FMU} is missing: run `cargo run --release -p packaging` first")
    return FMU


@pytest.fixture(scope="session")
def fmu3():
    if not FMU3.exists():
        pytest.fail(f"{FMU3} is missing: run `cargo run --release -p packaging` first")
    return FMU3


# The test command sets STICTION_NO_SKIPS=1: there every skip is a failure, so a platform that
# was not packaged, or a check that could not run, fails CI instead of passing it quietly.
NO_SKIPS = os.environ.get("STICTION_NO_SKIPS") == "1"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if NO_SKIPS and report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[-1] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = f"skipped, and STICTION_NO_SKIPS=1 makes a skip a failure: {reason}"
