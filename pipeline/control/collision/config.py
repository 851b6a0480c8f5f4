"""Schema of ``conf/control/collision``."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING


@dataclass
class CollisionConfig:
    """Sphere collision model settings (values in ``conf/control/collision/default.yaml``)."""

    margin: float = MISSING  # m added to every fitted sphere: the model is conservative by this
    sample_spacing: float = MISSING  # m, longest triangle edge when sampling geom surfaces
    coverage_tol: float = MISSING  # m: a sample counts as covered this far inside a sphere
    grid_resolution: float = MISSING  # m, cell size of the world distance grids
    cache_dir: str = MISSING  # fitted spheres and grids, keyed by geometry + settings hashes
    floor_contact_bodies: list[str] = MISSING  # regexes: robot bodies that may touch the floor
    self_collision: bool = MISSING
    self_exclude: list[list[str]] = MISSING  # extra robot body pairs never checked
    path_step: float = MISSING  # rad (joints) / m (base): interpolation step of path checks
