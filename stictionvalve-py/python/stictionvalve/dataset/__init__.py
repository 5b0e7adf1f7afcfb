"""Labelled sticky-loop datasets: `stictionvalve sweep` (`sweep.run`), read back with
`sweep.read(DIR)`. The loops' distribution is `distribution`'s docstring; the labels'
definitions are `labels`'; the two engines are `engines`'."""

from ..extras import require

require("sweep", "stictionvalve.dataset", ("scipy", "pandas", "pyarrow"))
from .partition import Settings  # noqa: E402
from .sweep import Outcome, read, run  # noqa: E402

__all__ = ["Outcome", "Settings", "read", "run"]
