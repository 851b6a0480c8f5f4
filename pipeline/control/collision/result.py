"""Results of batched collision checks: per configuration, the verdict and the deepest pair."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class CollisionResult:
    """``collides[i]``: configuration ``i`` has a sphere overlap that is not allowed.

    ``min_distance[i]`` is the least signed distance (m, negative: penetration) over the tested
    sphere pairs, exact below the checker's ``pad`` and clipped there. ``body[i]`` is the robot
    body of that pair (-1: nothing within ``pad``) and ``other[i]`` what it meets, an index into
    ``names`` (a geom of the world or the floor; ``ngeom + body id`` for the robot itself).
    """

    collides: np.ndarray  # (B,) bool
    min_distance: np.ndarray  # (B,)
    body: np.ndarray  # (B,) robot body id
    other: np.ndarray  # (B,)
    names: list[str]  # geom names, then body names
    ngeom: int

    def __len__(self) -> int:
        return len(self.collides)

    def pair(self, i: int) -> tuple[str, str] | None:
        """(robot body, world geom / floor / robot body) of the deepest pair of configuration ``i``."""
        if self.body[i] < 0 or self.other[i] < 0:
            return None
        return self.names[self.ngeom + int(self.body[i])], self.names[int(self.other[i])]

    def reason(self, i: int) -> str:
        pair = self.pair(i)
        if not self.collides[i] or pair is None:
            return "collision-free"
        return f"{pair[0]} hits {pair[1]} ({-1000.0 * self.min_distance[i]:.0f} mm deep)"
