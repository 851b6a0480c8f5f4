"""The sphere model of a scene: spheres per body, in body frames, fitted per collision geom.

Fits are cached per geom shape (a hash of the polytope and the fit settings), independent of
where the geom sits, so the left and right arm share one fit and a task that moves a fixture
reuses it. Plane geoms (the floor) stay analytic half-spaces.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import mujoco
import numpy as np

from pipeline.control.collision.cache import ArrayCache, digest
from pipeline.control.collision.config import CollisionConfig
from pipeline.control.collision.fitting import FitSettings, fit_spheres
from pipeline.control.collision.geometry import geom_pose, geom_shape, is_collision_geom, shape_key


@dataclass
class SphereSet:
    """Spheres in their bodies' frames."""

    centres: np.ndarray  # (K, 3)
    radii: np.ndarray  # (K,)
    body: np.ndarray  # (K,) body id
    geom: np.ndarray  # (K,) geom id the sphere was fitted to

    def subset(self, mask: np.ndarray) -> SphereSet:
        return SphereSet(self.centres[mask], self.radii[mask], self.body[mask], self.geom[mask])

    def __len__(self) -> int:
        return len(self.radii)


@dataclass
class SphereModel:
    robot: SphereSet  # robot links
    world: SphereSet  # every other body with collision geoms (fixtures, objects)
    planes: list[int]  # plane geom ids (half-spaces, checked analytically)
    settings: FitSettings


def fit_settings(cfg: CollisionConfig) -> FitSettings:
    return FitSettings(cfg.margin, cfg.sample_spacing, cfg.coverage_tol)


def build_sphere_model(
    model: mujoco.MjModel, robot_bodies: Iterable[int], cfg: CollisionConfig, cache: ArrayCache | None = None
) -> SphereModel:
    """Fit spheres to every collision geom of ``model``, split into robot and world."""
    cache = cache or ArrayCache(cfg.cache_dir)
    settings = fit_settings(cfg)
    robot = set(int(b) for b in robot_bodies)
    parts: dict[bool, list[SphereSet]] = {True: [], False: []}
    planes = []
    for g in range(model.ngeom):
        if not is_collision_geom(model, g):
            continue
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE:
            planes.append(g)
            continue
        body = int(model.geom_bodyid[g])
        parts[body in robot].append(_geom_spheres(model, g, settings, cache))
    return SphereModel(_concat(parts[True]), _concat(parts[False]), planes, settings)


def _geom_spheres(model: mujoco.MjModel, g: int, settings: FitSettings, cache: ArrayCache) -> SphereSet:
    shape = geom_shape(model, g)

    def build() -> dict[str, np.ndarray]:
        centres, radii = fit_spheres(shape, settings)
        return {"centres": centres, "radii": radii}

    fit = cache.get("geom", digest(shape_key(shape), settings.key()), build)
    pos, mat = geom_pose(model, g)
    k = len(fit["radii"])
    return SphereSet(
        centres=fit["centres"] @ mat.T + pos,
        radii=fit["radii"].copy(),
        body=np.full(k, model.geom_bodyid[g], dtype=np.int64),
        geom=np.full(k, g, dtype=np.int64),
    )


def _concat(sets: list[SphereSet]) -> SphereSet:
    if not sets:
        empty = np.zeros(0, dtype=np.int64)
        return SphereSet(np.zeros((0, 3)), np.zeros(0), empty, empty.copy())
    return SphereSet(
        np.concatenate([s.centres for s in sets]),
        np.concatenate([s.radii for s in sets]),
        np.concatenate([s.body for s in sets]),
        np.concatenate([s.geom for s in sets]),
    )
