"""Batched collision checks of robot configurations against a scene's sphere model.

A check takes full ``qpos`` vectors (batched), runs the robot's forward kinematics in numpy,
places the robot spheres, and tests them against

- the world bodies (fixtures, objects): distance-grid lookups (``worldcheck``),
- plane geoms (the floor): analytic half-spaces,
- the robot itself: sphere pairs of the body pairs MuJoCo would test (``selfcheck``),
both behind a broad phase on clusters of a few robot spheres (``clusters``).

Contacts the task wants are masked (``allow_contact``) or made tolerable by shrinking the
touching link's spheres (``shrink``), as HumanoidMimicGen does for a palm on a box.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

import mujoco
import numpy as np

from pipeline.control.collision.cache import ArrayCache, digest
from pipeline.control.collision.clusters import Clusters
from pipeline.control.collision.config import CollisionConfig
from pipeline.control.collision.grid import DistanceGrid
from pipeline.control.collision.kinematics import BatchKinematics
from pipeline.control.collision.model import build_sphere_model
from pipeline.control.collision.pairs import body_pair_filtered, geoms_compatible, self_pairs
from pipeline.control.collision.path import PathResult, first_collision, interpolate, quaternion_slices
from pipeline.control.collision.result import CollisionResult
from pipeline.control.collision.selfcheck import SelfPairs
from pipeline.control.collision.worldcheck import WorldCheck
from pipeline.spatial import mj_id

CHUNK = 4096  # configurations per block (bounds the (B, spheres, 3) temporaries)
SMALL_BATCH = 8  # at most this many configurations: sphere centres in one einsum (see sphere_centres)


class CollisionChecker:
    """Sphere-model collision checks of one robot in one scene.

    Args:
        model: the compiled scene.
        robot_bodies: body ids of the robot (its whole kinematic subtree).
        cfg: ``conf/control/collision``.
        entities: optional name -> body ids (a task entity and its sub-bodies), so that
            ``allow_contact``/``shrink`` accept entity names.
        data: world state (fixture and object poses); ``None``: the model's own poses.
    """

    def __init__(self, model, robot_bodies, cfg: CollisionConfig, entities=None, data=None, cache=None):
        self.model, self.cfg = model, cfg
        self.cache = cache or ArrayCache(cfg.cache_dir)
        self.spheres = build_sphere_model(model, robot_bodies, cfg, self.cache)
        rs = self.spheres.robot
        self.fk = BatchKinematics(model, robot_bodies)
        self.sphere_slot = np.array([self.fk.slot[int(b)] for b in rs.body], dtype=np.intp)
        self._by_slot = []
        for k in np.unique(self.sphere_slot):
            idx = np.flatnonzero(self.sphere_slot == k)
            assert idx[-1] - idx[0] + 1 == len(idx), "spheres of a body must be contiguous"
            self._by_slot.append((k, slice(int(idx[0]), int(idx[-1]) + 1)))
        self._local = rs.centres.astype(np.float32)
        self._names = [model.geom(g).name for g in range(model.ngeom)] + [
            model.body(b).name for b in range(model.nbody)
        ]
        self.entities = {k: [int(b) for b in v] for k, v in (entities or {}).items()}
        self._build_world()
        extra = {frozenset(self._body_id(n) for n in pair) for pair in cfg.self_exclude}
        pairs = self_pairs(model, sorted(set(rs.body.tolist())), extra) if cfg.self_collision else []
        self.clusters = Clusters(rs)
        self.self_pairs = SelfPairs(model, rs, self.clusters, pairs)
        self.world = WorldCheck(self.grids, self.spheres.planes, self.clusters)
        self._quats = quaternion_slices(model)
        self.reset_contacts()
        self.set_world(data)

    # ---- world -------------------------------------------------------------------------
    def _build_world(self) -> None:
        ws, h = self.spheres.world, self.cfg.grid_resolution
        self.pad = float(self.spheres.robot.radii.max(initial=0.0)) + 2.0 * h
        self.world_bodies = sorted(set(ws.body.tolist()))
        self.grids = []
        for b in self.world_bodies:
            sel = ws.subset(ws.body == b)
            key = digest(sel.centres.tobytes(), sel.radii.tobytes(), sel.geom.tobytes(), f"{h}/{self.pad}")

            def build(sel=sel):
                return DistanceGrid.build(sel.centres, sel.radii, sel.geom, h, self.pad).arrays()

            self.grids.append(DistanceGrid.from_arrays(self.cache.get("grid", key, build)))
        # Targets: world bodies, then planes.
        self.target_names = [self.model.body(b).name for b in self.world_bodies] + [
            self.model.geom(g).name for g in self.spheres.planes
        ]

    def set_world(self, data: mujoco.MjData | None = None) -> None:
        """Take fixture and object poses from ``data`` (kinematics must be current)."""
        if data is None:
            data = mujoco.MjData(self.model)
            mujoco.mj_kinematics(self.model, data)
        self.world_pose = [(data.xpos[b].copy(), data.xmat[b].reshape(3, 3).copy()) for b in self.world_bodies]
        self.plane_pose = [
            (data.geom_xpos[g].copy(), data.geom_xmat[g].reshape(3, 3)[:, 2].copy()) for g in self.spheres.planes
        ]

    # ---- allowed contacts and shrinking --------------------------------------------------
    def reset_contacts(self) -> None:
        """Back to the configured state: only the floor contacts of ``floor_contact_bodies``."""
        self.allowed = self._configured_allowed()
        self.shrinkage = np.zeros(self.allowed.shape)

    def _configured_allowed(self) -> np.ndarray:
        rs, m = self.spheres.robot, self.model
        n_targets = len(self.world_bodies) + len(self.spheres.planes)
        allowed = np.zeros((len(rs), n_targets), dtype=bool)
        for t, b in enumerate(self.world_bodies):  # what MuJoCo itself never tests
            ws_geoms = np.unique(self.spheres.world.geom[self.spheres.world.body == b])
            for s_body in np.unique(rs.body):
                rows = rs.body == s_body
                r_geoms = np.unique(rs.geom[rows])
                gi, gj = np.meshgrid(r_geoms, ws_geoms, indexing="ij")
                if body_pair_filtered(m, s_body, b) or not geoms_compatible(m, gi.ravel(), gj.ravel()).any():
                    allowed[rows, t] = True
        floor = [re.compile(p) for p in self.cfg.floor_contact_bodies]
        feet = np.array([any(p.fullmatch(m.body(b).name) for p in floor) for b in rs.body], dtype=bool)
        allowed[np.ix_(feet, np.arange(len(self.world_bodies), n_targets))] = True
        return allowed

    def contact_rules(self, checked: Iterable[int], pairs: Iterable[tuple[Iterable[int], Iterable[int]]] = ()):
        """An ``allowed`` matrix for ``check`` from body-level rules on top of the configured
        one (not the current ``allowed``, which ``allow_contact`` may have widened): only the
        world bodies ``checked`` are tested (the other bodies and the planes are allowed), and
        each of ``pairs`` (robot body ids, world body ids) may touch. The facade's contact rule
        is of this form: a robot body against a task entity, unless it is one meant to touch."""
        allowed = self._configured_allowed()
        rs, nw = self.spheres.robot, len(self.world_bodies)
        world = np.array(self.world_bodies, dtype=np.intp)
        allowed[:, :nw] |= ~np.isin(world, list(checked))
        allowed[:, nw:] = True
        for robot, others in pairs:
            rows = np.isin(rs.body, list(robot))
            allowed[np.ix_(rows, np.flatnonzero(np.isin(world, list(others))))] = True
        return allowed

    def allow_contact(self, robot_body: str, other: str) -> None:
        """Never report contacts between ``robot_body`` and ``other`` (an entity, body or plane)."""
        self.allowed[np.ix_(self._rows(robot_body), self._targets(other))] = True

    def allow_any_contact(self, other: str) -> None:
        """Never report contacts of any robot sphere with ``other`` (an entity, body or plane):
        what the robot carries along, which a check that slides the robot would leave behind."""
        self.allowed[:, self._targets(other)] = True

    def shrink(self, bodies: str | Iterable[str], amount: float, against: str | None = None) -> None:
        """Shrink the spheres of robot ``bodies`` by ``amount`` m when tested against ``against``
        (an entity, body or plane; ``None``: the whole world): a link meant to touch an object
        may then touch it, while going deep into it is still reported."""
        targets = self._targets(against) if against is not None else np.arange(self.allowed.shape[1])
        for body in [bodies] if isinstance(bodies, str) else bodies:
            self.shrinkage[np.ix_(self._rows(body), targets)] = amount

    def _body_id(self, name: str) -> int:
        return mj_id(self.model, "body", name, where="collision")

    def _rows(self, robot_body: str) -> np.ndarray:
        rows = np.flatnonzero(self.spheres.robot.body == self._body_id(robot_body))
        if not len(rows):
            raise KeyError(f"collision: robot body '{robot_body}' has no collision spheres")
        return rows

    def _targets(self, name: str) -> np.ndarray:
        if name in self.target_names and name not in self.entities:
            return np.array([self.target_names.index(name)])
        bodies = self.entities.get(name) or [self._body_id(name)]
        out = [t for t, b in enumerate(self.world_bodies) if b in bodies]
        if not out:
            raise KeyError(f"collision: '{name}' is not a world body, entity or plane with collision geoms")
        return np.array(out)

    # ---- checks ----------------------------------------------------------------------------
    def check(self, qpos: np.ndarray, allowed: np.ndarray | None = None) -> CollisionResult:
        """Check full ``qpos`` vectors, (B, nq) or (nq,); ``allowed`` (e.g. from
        ``contact_rules``) replaces the checker's own allowed contacts for this check."""
        qpos = np.atleast_2d(np.asarray(qpos, float))
        allowed = self.allowed if allowed is None else allowed
        parts = [self._check_block(qpos[s : s + CHUNK], allowed) for s in range(0, len(qpos), CHUNK)]
        dist, body, other = (np.concatenate(x) for x in zip(*parts, strict=True))
        return CollisionResult(dist < 0.0, dist, body, other, self._names, self.model.ngeom)

    def check_path(self, path: np.ndarray, step: float | None = None) -> PathResult:
        """Check a path of full ``qpos`` waypoints (T, nq), interpolated so that no joint moves
        more than ``step`` (rad or m; default ``path_step``) between samples."""
        samples, params = interpolate(path, step or self.cfg.path_step, self._quats)
        result = self.check(samples)
        first, param = first_collision(result, params)
        return PathResult(first, param, result, params)

    def sphere_centres(self, qpos: np.ndarray) -> np.ndarray:
        """World centres (B, S, 3) of the robot spheres (float32)."""
        pos, rot = self.fk.forward(qpos)
        pos, rot = pos.astype(np.float32), rot.astype(np.float32)
        local = self._local
        if len(qpos) <= SMALL_BATCH:
            # every sphere at once: a loop over the bodies costs ~20 numpy calls per solution,
            # most of a tracked step's check (one solution per control step)
            s = self.sphere_slot
            return pos[:, s] + np.einsum("bsij,sj->bsi", rot[:, s], local)
        out = np.empty((len(qpos), len(self.spheres.robot), 3), dtype=np.float32)
        for k, sl in self._by_slot:  # a body's spheres are contiguous (MuJoCo orders geoms by body)
            out[:, sl] = pos[:, k, None, :] + local[sl] @ rot[:, k].transpose(0, 2, 1)
        return out

    def _check_block(self, qpos: np.ndarray, allowed: np.ndarray):
        c = self.sphere_centres(qpos)
        centre = self.clusters.centres(c)
        rs = self.spheres.robot
        radius = np.maximum(rs.radii[:, None] - self.shrinkage, 0.0).astype(np.float32)  # (S, targets)
        best, sphere, other = self.world.distances(c, centre, radius, allowed, self.world_pose, self.plane_pose)
        # A self pair only matters where it beats the world's least distance.
        self_d, self_s, self_o = self.self_pairs.distances(c, centre, limit=best)
        better = self_d < best
        best[better], sphere[better] = self_d[better], self_s[better]
        other[better] = self.model.ngeom + rs.body[self_o[better]]
        body = np.where(sphere >= 0, rs.body[np.maximum(sphere, 0)], -1)
        return np.minimum(best, self.pad), body, other
