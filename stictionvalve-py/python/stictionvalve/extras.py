"""The package's optional parts: numpy is its only hard dependency. Each part names the extra
that brings what it needs, so a missing one is one clear line, not a bare ImportError.

    pip install 'stictionvalve[fit]'     # fit_valve, fit_loop, detect; the fit and detect commands
    pip install 'stictionvalve[sweep]'   # stictionvalve.dataset and the sweep command
    pip install 'stictionvalve[fmu]'     # the sweep's FMU engine (fmpy)
    pip install 'stictionvalve[excel]'   # fit and detect read .xlsx exports (openpyxl)
    pip install 'stictionvalve[all]'
"""

import importlib

# The extra's name: the modules it brings (import names), as pyproject.toml lists them.
EXTRAS = {
    "fit": ("scipy", "pandas", "pyarrow", "matplotlib"),
    "sweep": ("scipy", "pandas", "pyarrow", "dask", "distributed"),
    "fmu": ("fmpy",),
    "excel": ("openpyxl",),
}


class MissingExtra(ImportError):
    """What needs an extra that is not installed, and the pip command that installs it."""


def require(extra, what, modules=None):
    """Imports `modules` (default: all of the extra's) or raises MissingExtra for `what`."""
    missing = []
    for name in modules or EXTRAS[extra]:
        try:
            importlib.import_module(name)
        except ImportError:
            missing.append(name)
    if missing:
        raise MissingExtra(f"{what} needs the [{extra}] extra ({', '.join(missing)} not "
                           f"installed): pip install 'stictionvalve[{extra}]'")
