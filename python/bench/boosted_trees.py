"""Gradient-boosted trees for the combined verdict (`train_combined.py`), numpy only: a
logistic loss, each round a tree of depth DEPTH fitted to the loss's gradient and curvature
on the figures binned at their quantiles (Friedman, Ann. Statist. 29, 2001, 1189-1232, with
the second-order leaf values of Chen and Guestrin's XGBoost, KDD 2016). The model is written
in the format `stictionvalve.detection.combine.score` reads, which every prediction here goes
through: one evaluator for training and use.

A figure the record cannot give (nan) takes the training records' median.
"""

import numpy as np
from stictionvalve.detection.combine import leaf

DEPTH = 2
ROUNDS = 150
RATE = 0.1
LEAF = 15  # records, at least, in each leaf
BINS = 24  # quantile cuts of each figure a split may use
L2 = 1.0  # on the leaf values


def fit(x, y, names, rounds=ROUNDS):
    """The model dict (`combine.score`'s format) of the records' figures x (rows, in the order
    of `names`) and labels y (1 sticky, 0 not)."""
    fill = np.nanmedian(x, axis=0)
    filled = np.where(np.isfinite(x), x, fill)
    cuts = [np.unique(np.quantile(column, np.linspace(0, 1, BINS + 1)[1:-1]))
            for column in filled.T]
    binned = np.column_stack([np.searchsorted(c, column, side="left")
                              for c, column in zip(cuts, filled.T)])
    share = min(max(float(np.mean(y)), 1e-6), 1 - 1e-6)  # a fold of one class
    base = float(np.log(share / (1 - share)))
    logits = np.full(len(y), base)
    records = [dict(zip(names, row)) for row in filled]  # as `leaf` reads them
    trees = []
    for _ in range(rounds):
        p = 1 / (1 + np.exp(-logits))
        tree = _grow(np.arange(len(y)), y - p, p * (1 - p), binned, cuts, names, 0)
        trees.append(tree)
        logits += RATE * np.array([leaf(tree, record) for record in records])
    return {"fill": {n: float(v) for n, v in zip(names, fill)}, "base": base, "rate": RATE,
            "trees": trees}


def _grow(rows, gradient, curvature, binned, cuts, names, level):
    """A node over `rows`: a leaf value, or (name, cut, node at or below, node above)."""
    total_g, total_h = gradient[rows].sum(), curvature[rows].sum()
    value = float(total_g / (total_h + L2))
    if level == DEPTH or len(rows) < 2 * LEAF:
        return value
    best = None
    for j, c in enumerate(cuts):
        width = len(c) + 1
        at = binned[rows, j]
        count = np.cumsum(np.bincount(at, minlength=width))[:-1]
        g = np.cumsum(np.bincount(at, gradient[rows], width))[:-1]
        h = np.cumsum(np.bincount(at, curvature[rows], width))[:-1]
        allowed = (count >= LEAF) & (len(rows) - count >= LEAF)
        if not allowed.any():
            continue
        gain = g * g / (h + L2) + (total_g - g) ** 2 / (total_h - h + L2)
        gain = np.where(allowed, gain - total_g * total_g / (total_h + L2), -np.inf)
        b = int(np.argmax(gain))
        if best is None or gain[b] > best[0]:
            best = (gain[b], j, b)
    if best is None or not best[0] > 0:
        return value
    _, j, b = best
    below = binned[rows, j] <= b
    return (names[j], float(cuts[j][b]),
            _grow(rows[below], gradient, curvature, binned, cuts, names, level + 1),
            _grow(rows[~below], gradient, curvature, binned, cuts, names, level + 1))
