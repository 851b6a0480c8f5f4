"""Paired measurements: a candidate and its baseline in short interleaved blocks.

On a machine that other jobs share, speed moves from minute to minute: timing the candidate
for a while and then the baseline puts a slow minute on one side only. Here they alternate in
short blocks (A B, then B A, so neither always runs first), each pair of neighbouring blocks
gives one ratio, and the result is the median of those ratios with its interquartile range:
a slow spell spoils a few pairs, not the figure.

Usage, for two callables that each run one block of work::

    from benchmarks.paired import paired

    r = paired(lambda: run_env(1500), lambda: run_raw(1500), blocks=30, work=1500)
    r["ratio"]        # median over pairs of candidate rate / baseline rate
    r["ratio_iqr"]    # [25th, 75th percentile] of those ratios
    r["blocks"]       # pairs measured
    r["candidate"]["per_s"], r["baseline"]["per_s"]   # median rates (work units per second)

A block's callable may return the work it did (e.g. simulated seconds); otherwise ``work``
(default 1) counts per block. Each block is timed in wall time and in process CPU time; the
CPU-time ratio (``ratio_cpu``) is what other processes on the machine disturb least.

Where the pairs come from elsewhere (a generation trial and the bare replay that follows it),
``summarize_pairs(candidate_rates, baseline_rates)`` gives the same summary.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np


def spread(values: Sequence[float]) -> dict:
    """Median, interquartile range and count of ``values``."""
    v = np.asarray(values, dtype=float)
    if not len(v):
        return {"median": None, "iqr": None, "n": 0}
    q1, q2, q3 = np.percentile(v, [25, 50, 75])
    return {"median": float(q2), "iqr": [float(q1), float(q3)], "n": len(v)}


def summarize_pairs(
    candidate_rates: Sequence[float],
    baseline_rates: Sequence[float],
    candidate_cpu_rates: Sequence[float] | None = None,
    baseline_cpu_rates: Sequence[float] | None = None,
) -> dict:
    """The paired summary of per-pair rates (pair ``i``: ``candidate_rates[i]`` measured next to
    ``baseline_rates[i]``): the median ratio, its IQR and the number of pairs; with CPU-time
    rates also ``ratio_cpu``."""
    c, b = np.asarray(candidate_rates, float), np.asarray(baseline_rates, float)
    if len(c) != len(b):
        raise ValueError(f"paired: {len(c)} candidate rates vs {len(b)} baseline rates")
    ratio = spread(c / b)
    out = {
        "ratio": ratio["median"],
        "ratio_iqr": ratio["iqr"],
        "blocks": ratio["n"],
        "candidate": {"per_s": spread(c)["median"], "per_s_iqr": spread(c)["iqr"]},
        "baseline": {"per_s": spread(b)["median"], "per_s_iqr": spread(b)["iqr"]},
    }
    if candidate_cpu_rates is not None and baseline_cpu_rates is not None:
        cpu = spread(np.asarray(candidate_cpu_rates, float) / np.asarray(baseline_cpu_rates, float))
        out["ratio_cpu"], out["ratio_cpu_iqr"] = cpu["median"], cpu["iqr"]
    return out


def _clocks() -> tuple[float, float]:
    return time.perf_counter(), time.process_time()


def _timed(fn: Callable[[], object], work: float) -> tuple[float, float]:
    """(work per wall second, work per CPU second) of one block."""
    w0, c0 = _clocks()
    done = fn()
    w1, c1 = _clocks()
    wall, cpu = w1 - w0, c1 - c0
    amount = float(done) if isinstance(done, int | float) and not isinstance(done, bool) else work
    return amount / wall, amount / max(cpu, 1e-9)


def paired(
    candidate: Callable[[], object],
    baseline: Callable[[], object],
    *,
    blocks: int = 20,
    warmup: int = 1,
    work: float = 1.0,
) -> dict:
    """Run ``candidate`` and ``baseline`` alternately, ``blocks`` times each (after ``warmup``
    unrecorded pairs), and summarize the per-pair rate ratios (see the module docstring).

    Args:
        candidate: one block of the measured work; may return the amount of work it did.
        baseline: one block of the reference work, the same size as the candidate's.
        blocks: pairs recorded (at least 4 for a meaningful IQR).
        warmup: pairs run first and discarded (caches, lazy initialisation).
        work: work units per block when the callables return nothing.

    Returns:
        ``summarize_pairs`` of the recorded pairs: ``ratio`` (median candidate rate / baseline
        rate), ``ratio_iqr``, ``blocks``, ``ratio_cpu``/``ratio_cpu_iqr`` (process CPU time),
        and per side the median rate and its IQR.
    """
    if blocks < 1:
        raise ValueError("paired: blocks must be >= 1")
    rates = {"c": [], "b": [], "cc": [], "bc": []}
    for i in range(warmup + blocks):
        # A B, then B A: whichever side runs second in a pair does not always do so.
        order = (("c", candidate), ("b", baseline)) if i % 2 == 0 else (("b", baseline), ("c", candidate))
        got = {side: _timed(fn, work) for side, fn in order}
        if i >= warmup:
            for side, (wall_rate, cpu_rate) in got.items():
                rates[side].append(wall_rate)
                rates[side + "c"].append(cpu_rate)
    return summarize_pairs(rates["c"], rates["b"], rates["cc"], rates["bc"])
