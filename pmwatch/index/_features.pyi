"""The features of many PMIs in one pass, compiled (``_features.c``; optional: see
:mod:`pmwatch.index.join`)."""

import numpy as np
from numpy.typing import NDArray

def accumulate(
    ch: NDArray[np.int32],
    t: NDArray[np.int64],
    val: NDArray[np.float64],
    offsets: NDArray[np.int64],
    edges: NDArray[np.int64],
    size: int,
    bins: int,
    count: NDArray[np.int64],
    total: NDArray[np.float64],
    squares: NDArray[np.float64],
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
    rough: NDArray[np.float64],
    n_cell: NDArray[np.int64],
    s_cell: NDArray[np.float64],
    /,
) -> None:
    """Add the samples (PMI i's are ``offsets[i]:offsets[i + 1]``, in time order) into the per-key
    outputs, key = i * size + ch, in place (C-contiguous arrays of exactly these dtypes)."""
