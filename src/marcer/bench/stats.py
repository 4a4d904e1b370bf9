"""The one percentile every benchmark reports: nearest rank, so it is a value that was measured."""

from __future__ import annotations

import math
from collections.abc import Iterable


def percentile(values: Iterable[float], q: float, empty: float = math.nan) -> float:
    """The q-quantile (0 < q <= 1) by nearest rank: the smallest measured value with at least
    q of the values at or below it; empty when there are none."""
    ordered = sorted(values)
    if not ordered:
        return empty
    return ordered[min(len(ordered) - 1, max(0, math.ceil(q * len(ordered)) - 1))]
