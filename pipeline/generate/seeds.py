"""Trial seeds and shards: trial i's seed depends only on (task, i), so any split of the
trials over workers or shards generates the same episodes."""

from __future__ import annotations

import hashlib


def trial_seed(task: str, trial: int) -> int:
    return int.from_bytes(hashlib.sha256(f"{task}:{trial}".encode()).digest()[:4], "little")


def shard_trials(max_trials: int, shard: int, num_shards: int) -> list[int]:
    if not 0 <= shard < num_shards:
        raise ValueError(f"shard {shard} not in [0, {num_shards})")
    return list(range(shard, max_trials, num_shards))
