"""What the generator is asked for (a query in the global frame), below both the generator
and the retrieval that initialises it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.hoi.representation import HoiSequence


@dataclass
class HoiQuery:
    """What to generate, in the global frame.

    Attributes:
        task: task name (selects the BPS); prompt: the text.
        initial: one frame, the initial humanoid and object pose (its time is the start).
        n_keys: number of key actions to generate (>= window keys).
        waypoints: global key index -> object (x, y).
        target: final object position (x, y, z).
    """

    task: str
    prompt: str
    initial: HoiSequence
    n_keys: int
    waypoints: dict[int, np.ndarray]
    target: np.ndarray


def query_from_keys(keys: HoiSequence, task: str, prompt: str, waypoint_every: int) -> HoiQuery:
    """The query whose answer ``keys`` is (conditions taken from ground truth)."""
    wps = {g: keys.obj_pos[g, :2].copy() for g in range(1, len(keys)) if g % waypoint_every == 0}
    return HoiQuery(task, prompt, keys.take([0]), len(keys), wps, keys.obj_pos[-1].copy())
