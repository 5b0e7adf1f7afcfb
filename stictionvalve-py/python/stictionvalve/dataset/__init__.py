"""Labelled sticky-loop datasets: `stictionvalve sweep` (`sweep.run`), read back with
`sweep.read(DIR)`. The loops' distribution is `distribution`'s docstring; the labels'
definitions are `labels`'; the two engines are `engines`'."""

from .partition import Settings
from .sweep import Outcome, read, run

__all__ = ["Outcome", "Settings", "read", "run"]
