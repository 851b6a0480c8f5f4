"""Path checks: interpolate a sequence of configurations finely enough, check the whole batch,
and report the first waypoint that cannot be reached without a collision."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from pipeline.control.collision.result import CollisionResult


@dataclass
class PathResult:
    """``first_index``: the first waypoint whose approach (the segment from the previous
    waypoint, that waypoint included) collides; ``None`` if the whole path is free.
    ``param``: the path parameter of the first colliding sample (``i + s``, s in [0, 1])."""

    first_index: int | None
    param: float | None
    samples: CollisionResult  # every interpolated configuration, in path order
    sample_param: np.ndarray  # path parameter of each sample

    @property
    def collides(self) -> bool:
        return self.first_index is not None

    def reason(self) -> str:
        if self.first_index is None:
            return "collision-free"
        k = int(np.argmax(self.samples.collides))
        return f"waypoint {self.first_index} (at {self.param:.2f}): {self.samples.reason(k)}"


def quaternion_slices(model: mujoco.MjModel) -> list[slice]:
    """qpos slices that hold unit quaternions (free and ball joints)."""
    out = []
    for j in range(model.njnt):
        adr = int(model.jnt_qposadr[j])
        if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
            out.append(slice(adr + 3, adr + 7))
        elif model.jnt_type[j] == mujoco.mjtJoint.mjJNT_BALL:
            out.append(slice(adr, adr + 4))
    return out


def interpolate(path: np.ndarray, step: float, quats: list[slice]) -> tuple[np.ndarray, np.ndarray]:
    """Samples along a piecewise-linear path, no coordinate moving more than ``step`` between two.

    Quaternions are interpolated linearly and renormalised (the shorter way round), with their
    angle counted against ``step``. Returns the samples (M, nq) and their path parameters.
    """
    path = np.asarray(path, float)
    if len(path) == 1:
        return path.copy(), np.zeros(1)
    a, b = path[:-1], path[1:].copy()
    for sl in quats:  # q and -q are one rotation: take the nearer sign
        flip = np.einsum("ij,ij->i", a[:, sl], b[:, sl]) < 0
        b[flip, sl] *= -1.0
    delta = np.abs(b - a)
    for sl in quats:
        dot = np.clip(np.abs(np.einsum("ij,ij->i", a[:, sl], b[:, sl])), 0.0, 1.0)
        delta[:, sl] = 0.0
        delta[:, sl.start] = 2.0 * np.arccos(dot)
    n = np.maximum(1, np.ceil(delta.max(axis=1) / step)).astype(int)
    seg = np.repeat(np.arange(len(n)), n)
    frac = np.concatenate([np.arange(k) / k for k in n])
    samples = a[seg] + frac[:, None] * (b[seg] - a[seg])
    samples = np.vstack([samples, path[-1:]])
    params = np.append(seg + frac, float(len(path) - 1))
    for sl in quats:
        samples[:, sl] /= np.linalg.norm(samples[:, sl], axis=1, keepdims=True)
    return samples, params


def first_collision(result: CollisionResult, params: np.ndarray) -> tuple[int | None, float | None]:
    hit = np.flatnonzero(result.collides)
    if not len(hit):
        return None, None
    p = float(params[hit[0]])
    return int(np.ceil(p - 1e-9)), p
