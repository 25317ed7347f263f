"""Lightness-rank quantile curves of a set of CIELAB colours: how a coat's colours are compared and transferred.

Its own module because the committed candidate table (:mod:`animallift.coat.candidates`) stores curves of painted
coats: the table's digest covers this file and the painting code, not the photo side of the coat.
"""
from __future__ import annotations

import numpy as np

QUANTILES = np.linspace(0.02, 0.98, 25)


def quantile_curves(lab: np.ndarray) -> np.ndarray:
    """float64 [Q,3]: L* quantiles and the mean a*, b* of the pixels in each lightness rank bin."""
    order = np.argsort(lab[:, 0], kind="stable")
    s = lab[order]
    edges = np.linspace(0, len(s), len(QUANTILES) + 1).astype(int)
    out = np.empty((len(QUANTILES), 3))
    for i in range(len(QUANTILES)):
        chunk = s[edges[i]:max(edges[i + 1], edges[i] + 1)]
        out[i] = [np.median(chunk[:, 0]), chunk[:, 1].mean(), chunk[:, 2].mean()]
    return out
