"""Joining sensing samples to motion executions: the reorder window and the features of a PMI.

Samples wait in a short reorder window, then are *released* in time order. A motion execution
(PMI) covering ``[start, end)`` gets its features once every sample before ``end`` has been
released: per channel the count, sum, sum of squares, minimum and maximum of the samples with
``start <= t < end``. The features are computed in one pass over the released samples in time
order, so they do not depend on how the input was chunked or when the process restarted.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pmwatch.channels import by_channel
from pmwatch.parse.sensing import Samples

try:
    from pmwatch.index import _features
except ImportError:  # built without a C compiler: the numpy passes
    _features = None  # type: ignore[assignment]  # the stub declares the module; None where it was not built

NEVER = np.iinfo(np.int64).min // 4
_F32_MAX = float(np.finfo(np.float32).max)


PROFILE_BINS = 32


@dataclass(slots=True)
class Features:
    """Per-channel statistics of one PMI's samples (arrays indexed by the present channels).

    ``profile`` is the curve resampled to ``PROFILE_BINS`` equal time bins over [START, END)
    (the mean of each bin, NaN for an empty one), in float32 as the store and the engine keep it
    (half the memory of the features waiting for a commit); ``rough`` the mean absolute second
    difference of consecutive samples, which an oscillation raises even when it leaves the mean
    unchanged."""

    channels: np.ndarray
    count: np.ndarray
    sum: np.ndarray
    sumsq: np.ndarray
    min: np.ndarray
    max: np.ndarray
    rough: np.ndarray
    profile: np.ndarray  # (channels, PROFILE_BINS), float32
    last_t: int  # time of the PMI's last sample, NEVER if it has none


def features(windows: list[tuple[Samples, int, int]], bins: int = PROFILE_BINS) -> list[Features]:
    """The statistics of each PMI's ``samples`` (in time order, within [start, end)) per channel
    present, for several PMIs with one pass of numpy calls over all their samples.

    Samples are keyed by (PMI, channel); every sum adds a key's samples in their time order, so
    each PMI's numbers are those of computing it alone."""
    filled = [i for i, (s, _, _) in enumerate(windows) if len(s)]
    made = dict(zip(filled, _features_of([windows[i] for i in filled], bins))) if filled else {}
    return [made[i] if i in made else _no_features(bins) for i in range(len(windows))]


def _no_features(bins: int) -> Features:
    """The features of a PMI without samples."""
    empty = np.empty(0)
    return Features(
        np.empty(0, np.int32), np.empty(0, np.int64), empty, empty, empty, empty, empty, np.empty((0, bins), np.float32), NEVER
    )


def _features_of(windows: list[tuple[Samples, int, int]], bins: int) -> list[Features]:
    """:func:`features` of PMIs that all have samples."""
    lengths = np.array([len(s) for s, _, _ in windows])
    ch = np.concatenate([s.ch for s, _, _ in windows])
    val = np.concatenate([s.val for s, _, _ in windows])
    size = int(ch.max()) + 1
    # profile: bin b holds the samples with start + b·span/bins <= t < start + (b+1)·span/bins, that
    # is with t >= start + ceil(b·span/bins)
    start = np.array([w[1] for w in windows], np.int64)
    span = np.maximum(1, np.array([w[2] for w in windows], np.int64) - start)
    edges = start[:, None] + (np.arange(1, bins, dtype=np.int64) * span[:, None] + bins - 1) // bins
    sums = _accumulated if _features is not None else _sorted_sums
    count, total, squares, lo, hi, s_rough, n_cell, s_cell = sums(windows, lengths, ch, val, edges, size, bins)
    n_rough = np.maximum(count - 2, 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        rough = np.where(n_rough > 0, s_rough / np.maximum(n_rough, 1), np.nan)
        # float32 like every profile; a damaged value beyond its range (1e308) is clipped, not inf
        profile = np.clip(s_cell / n_cell, -_F32_MAX, _F32_MAX).astype(np.float32)
    out = []
    for i, (s, _, _) in enumerate(windows):
        present = np.flatnonzero(count[i])
        out.append(
            Features(
                present.astype(np.int32),
                count[i, present],
                total[i, present],
                squares[i, present],
                lo[i, present],
                hi[i, present],
                rough[i, present],
                profile[i, present],
                int(s.t[-1]),
            )
        )
    return out


_Sums = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def _accumulated(
    windows: list[tuple[Samples, int, int]],
    lengths: np.ndarray,
    ch: np.ndarray,
    val: np.ndarray,
    edges: np.ndarray,
    size: int,
    bins: int,
) -> _Sums:
    """Per (PMI, channel): count, sum, sum of squares, minimum, maximum and the sum of absolute
    second differences, (n, size); per profile cell its count and sum, (n, size, bins): one
    pass of the C module over the samples."""
    assert _features is not None
    n = len(windows)
    count, n_cell = np.zeros((n, size), np.int64), np.zeros((n, size, bins), np.int64)
    total, squares, s_rough, s_cell = np.zeros((n, size)), np.zeros((n, size)), np.zeros((n, size)), np.zeros((n, size, bins))
    lo, hi = np.full((n, size), np.inf), np.full((n, size), -np.inf)
    offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    t = np.concatenate([s.t for s, _, _ in windows]).astype(np.int64, copy=False)
    _features.accumulate(
        ch.astype(np.int32, copy=False),
        t,
        val.astype(np.float64, copy=False),
        offsets,
        np.ascontiguousarray(edges),
        size,
        bins,
        count,
        total,
        squares,
        lo,
        hi,
        s_rough,
        n_cell,
        s_cell,
    )
    return count, total, squares, lo, hi, s_rough, n_cell, s_cell


def _sorted_sums(
    windows: list[tuple[Samples, int, int]],
    lengths: np.ndarray,
    ch: np.ndarray,
    val: np.ndarray,
    edges: np.ndarray,
    size: int,
    bins: int,
) -> _Sums:
    """:func:`_accumulated` in numpy passes (pmwatch built without its C modules): the samples
    sorted stably by (PMI, channel), every sum a bincount in their time order."""
    n = len(windows)
    pmi = np.repeat(np.arange(n), lengths)
    key = pmi * size + ch
    count = np.bincount(key, minlength=n * size).reshape(n, size)
    total = np.bincount(key, weights=val, minlength=n * size).reshape(n, size)
    squares = np.bincount(key, weights=val * val, minlength=n * size).reshape(n, size)
    # the samples of each key together, in time order: extremes per key, and roughness
    order = by_channel(key)
    k_sorted, v_sorted = key[order], val[order]
    firsts = np.flatnonzero(np.concatenate([[True], k_sorted[1:] != k_sorted[:-1]]))
    lo = np.full(n * size, np.inf)
    hi = np.full(n * size, -np.inf)
    with np.errstate(invalid="ignore"):  # a NaN is its key's extreme
        lo[k_sorted[firsts]] = np.minimum.reduceat(v_sorted, firsts)
        hi[k_sorted[firsts]] = np.maximum.reduceat(v_sorted, firsts)
    # a key of c samples has c - 2 second differences; those spanning two keys weigh +0.0, which
    # leaves every sum as it is (sums of absolute values start at +0.0 and never reach -0.0)
    second = 2 * v_sorted[1:-1]  # |a - 2b + c|, in that order, in one array
    np.subtract(v_sorted[2:], second, out=second)
    second += v_sorted[:-2]
    np.abs(second, out=second)
    second[k_sorted[2:] != k_sorted[:-2]] = 0.0
    s_rough = np.bincount(k_sorted[2:], weights=second, minlength=n * size).reshape(n, size)
    # each PMI's samples are in time order, so its profile bins are runs found by bisection
    ends = np.cumsum(lengths)
    cuts = np.empty((n, bins + 1), np.int64)
    cuts[:, 0], cuts[:, -1] = ends - lengths, ends
    for i, (s, _, _) in enumerate(windows):
        cuts[i, 1:-1] = cuts[i, 0] + np.searchsorted(s.t, edges[i], side="left")
    b = np.repeat(np.tile(np.arange(bins, dtype=np.int64), n), np.diff(cuts, axis=1).reshape(-1))
    cell = key.astype(np.int64) * bins + b
    n_cell = np.bincount(cell, minlength=n * size * bins).reshape(n, size, bins)
    s_cell = np.bincount(cell, weights=val, minlength=n * size * bins).reshape(n, size, bins)
    return count, total, squares, lo.reshape(n, size), hi.reshape(n, size), s_rough, n_cell, s_cell


@dataclass
class SampleJoin:
    """Samples of one device between arrival and their last use by a PMI.

    Pending and released samples are kept as the parts they were read in (each in time order,
    one after the other), not copied into one array at every release: a part is cut where the
    window lets go, and small parts (live, a few frames each) are joined."""

    reorder_ms: int
    sense_wm: int = NEVER  # latest sample time seen
    released_upto: int = NEVER  # every sample with t <= this has been released
    released: list[Samples] = field(default_factory=list)
    pending: list[Samples] = field(default_factory=list)
    late: int = 0

    def add(self, samples: Samples) -> int:
        """Take newly read samples; return how many arrived too late and were dropped."""
        if len(samples) == 0:
            return 0
        # too late: released already, or more than the window older than a value read before
        late = (samples.t <= self.released_upto) | (samples.t < self.sense_wm - self.reorder_ms)
        n_late = int(late.sum())
        if n_late:
            samples = samples.take(~late)
            self.late += n_late
        if len(samples):
            self.pending.append(samples)
            self.sense_wm = max(self.sense_wm, int(samples.t.max()))
        return n_late

    def release(self, upto: int | None = None) -> list[Samples]:
        """Release, in time order, every pending sample the reorder window lets go (or up to
        ``upto`` when the stream has ended); return them, in parts."""
        limit = self.sense_wm - self.reorder_ms if upto is None else upto
        if limit <= self.released_upto or not self.pending:
            self.released_upto = max(self.released_upto, limit)
            return []
        parts = [p.in_time_order() for p in self.pending]  # as read, each is in order already (the reader sorts it)
        if any(a.t[-1] > b.t[0] for a, b in zip(parts, parts[1:])):  # parts that overlap in time
            pending = Samples.concat(parts)
            parts = [pending.take(np.argsort(pending.t, kind="stable"))]
        out, rest = [], []
        for part in parts:
            cut = int(np.searchsorted(part.t, limit, side="right"))
            if cut:
                out.append(part.take(slice(0, cut)))
            if cut < len(part):
                rest.append(part.take(slice(cut, None)))
        self.pending = coalesce(rest)
        out = coalesce(out)
        self.released = coalesce(self.released + out)
        self.released_upto = limit
        return out

    def ready(self, end: int) -> bool:
        """True once every sample before ``end`` has been released."""
        return self.released_upto >= end - 1

    def take(self, start: int, end: int) -> Samples:
        """Released samples with ``start <= t < end`` (a view when they lie in one part)."""
        found = []
        for part in self.released:
            if part.t[-1] >= start and part.t[0] < end:
                lo, hi = np.searchsorted(part.t, [start, end], side="left")
                found.append(part.take(slice(int(lo), int(hi))))
        return Samples.concat(found)

    def discard_before(self, t: int) -> None:
        """Forget released samples no PMI can need any more (those before ``t``)."""
        parts = self.released
        gone = 0
        while gone < len(parts) and parts[gone].t[-1] < t:
            gone += 1
        del parts[:gone]
        if parts and parts[0].t[0] < t:
            parts[0] = parts[0].take(slice(int(np.searchsorted(parts[0].t, t, side="left")), None))

    @property
    def held(self) -> int:
        """Samples in memory (released and pending)."""
        return sum(len(p) for p in self.released) + sum(len(p) for p in self.pending)


def coalesce(parts: list[Samples], small: int = 4096) -> list[Samples]:
    """Non-empty parts in order, each run of parts smaller than ``small`` joined into one (large
    parts are kept as they are, not copied)."""
    out: list[Samples] = []
    run: list[Samples] = []
    for part in parts:
        if len(part) >= small:
            if run:
                out.append(Samples.concat(run))
                run = []
            out.append(part)
        elif len(part):
            run.append(part)
    if run:
        out.append(Samples.concat(run))
    return out
