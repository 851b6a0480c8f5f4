"""Evaluating a task's success predicate on simulation state ("ever" and "final")."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from pipeline.spatial import mj_id, pair_mask
from pipeline.task import predicates as P

KIND = mujoco.mjtObj


class _Names:
    """Resolves predicate names to model ids."""

    def __init__(
        self,
        model: mujoco.MjModel,
        robot_bodies,
        palm_sites: dict[str, int],
        hand_bodies: list[int],
    ):
        self.m = model
        self.robot_bodies = set(int(b) for b in robot_bodies)
        self.palm_sites = list(palm_sites.values())
        self.hand_bodies = hand_bodies

    def body(self, name: str, optional: bool = False) -> int:
        return mj_id(self.m, "body", name, optional=optional)

    def point(self, name: str):
        """A site's or body's world position, as a getter on data."""
        sid = mj_id(self.m, "site", name, optional=True)
        if sid >= 0:
            return lambda d: d.site_xpos[sid]
        bid = self.body(name)
        return lambda d: d.xpos[bid]

    def geoms(self, name: str) -> np.ndarray:
        """Geoms of an entity with its child bodies, of the whole robot, the floor, or one
        geom (``entity/geom``)."""
        m = self.m
        if name == "robot":
            bodies = self.robot_bodies
        elif name == "floor":
            return np.array([mj_id(m, "geom", "floor")])
        elif (root := self.body(name, optional=True)) >= 0:
            bodies = {b for b in range(m.nbody) if _under(m, b, root)}
        else:
            return np.array([mj_id(m, "geom", name)])
        return np.array([g for g in range(m.ngeom) if m.geom_bodyid[g] in bodies], dtype=int)


def _under(m, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = m.body_parentid[body]
    return False


def _norm(v: np.ndarray) -> float:
    # np.linalg.norm's own formula for a real vector (sqrt of the dot product), without its
    # dispatch: the terms run at every recorded state of every trial
    return math.sqrt(float(v @ v))


def _in_range(v: float, lo, hi) -> bool:
    return (lo is None or v >= lo) and (hi is None or v <= hi)


def _contact_fn(ga: np.ndarray, gb: np.ndarray, ngeom: int):
    touching = pair_mask(ngeom, ga, gb)  # evaluated at every recorded state

    def fn(d, _init) -> bool:
        if d.ncon == 0:
            return False
        g = d.contact.geom[: d.ncon]
        return bool(touching[g[:, 0], g[:, 1]].any())

    return fn


def _compile(node: P.Node, names: _Names):
    if node.op == "all":
        kids = [_compile(c, names) for c in node.children]
        return lambda d, i: all(k(d, i) for k in kids)
    if node.op == "any":
        kids = [_compile(c, names) for c in node.children]
        return lambda d, i: any(k(d, i) for k in kids)
    if node.op == "not":
        kid = _compile(node.children[0], names)
        return lambda d, i: not kid(d, i)
    t, m = node.term, names.m
    if isinstance(t, P.Height):
        b = names.body(t.body)
        ref = names.point(t.above) if t.above else (lambda d: (0.0, 0.0, 0.0))
        return lambda d, i: _in_range(d.xpos[b][2] - ref(d)[2], t.min, t.max)
    if isinstance(t, P.Rise):
        b = names.body(t.body)
        return lambda d, i: _in_range(d.xpos[b][2] - i["xpos"][b][2], t.min, t.max)
    if isinstance(t, P.Upright):
        b = names.body(t.body)
        return lambda d, i: d.xmat[b][8] > t.min_cos
    if isinstance(t, P.Contact):
        return _contact_fn(names.geoms(t.a), names.geoms(t.b), m.ngeom)
    if isinstance(t, P.Grasped):
        hands = np.array([g for g in range(m.ngeom) if m.geom_bodyid[g] in names.hand_bodies])
        return _contact_fn(names.geoms(t.body), hands, m.ngeom)
    if isinstance(t, P.NearHand | P.HandsFar):
        b, sites = names.body(t.body), names.palm_sites

        def dists(d):
            return [_norm(d.site_xpos[s] - d.xpos[b]) for s in sites]

        if isinstance(t, P.NearHand):
            return lambda d, i: min(dists(d)) <= t.max_dist
        return lambda d, i: min(dists(d)) > t.min_dist
    if isinstance(t, P.Joint):
        adr = m.jnt_qposadr[mj_id(m, "joint", t.name)]
        return lambda d, i: _in_range(d.qpos[adr], t.min, t.max)
    if isinstance(t, P.PlanarDistance):
        pa, pb = names.point(t.a), names.point(t.b)
        return lambda d, i: _norm(np.subtract(pa(d)[:2], pb(d)[:2])) <= t.max
    if isinstance(t, P.Static):
        b = names.body(t.body)

        vel = np.zeros(6)  # one buffer: this runs at every recorded state

        def static(d, i) -> bool:
            mujoco.mj_objectVelocity(m, d, KIND.mjOBJ_BODY, b, vel, 0)
            return _norm(vel[3:]) <= t.max_lin and _norm(vel[:3]) <= t.max_ang

        return static
    raise AssertionError(f"unhandled predicate term {node.op}")


@dataclass
class SuccessResult:
    ever: bool
    final: bool
    first_success_t: float | None


class SuccessEvaluator:
    """Tracks a task's success predicate over an episode.

    ``ever``: the predicate held for ``hold_s`` at some point; ``final``: it holds (for
    ``hold_s``) at the last update.
    """

    def __init__(self, scene):
        task = scene.task
        node = P.check_task(task, f"tasks/{task.name}.yaml")
        hands = [mj_id(scene.model, "body", b) for b in scene.robot_cfg.hands.adhesion_bodies.values()]
        names = _Names(scene.model, scene.robot.body_ids, scene.robot.palm_site_ids, hands)
        self._fn = _compile(node, names)
        self.hold_s = task.success.hold_s
        self.reset(None)

    def reset(self, data) -> None:
        self._initial = None if data is None else {"xpos": data.xpos.copy()}
        self._since: float | None = None
        self._ever_t: float | None = None
        self._now = False

    def holds(self, data) -> bool:
        """The bare predicate on the current state."""
        return bool(self._fn(data, self._initial))

    def update(self, data) -> bool:
        now = self.holds(data)
        t = float(data.time)
        self._since = (self._since if self._since is not None else t) if now else None
        self._now = now and (t - self._since) >= self.hold_s - 1e-9
        if self._now and self._ever_t is None:
            self._ever_t = t
        return self._now

    def result(self) -> SuccessResult:
        return SuccessResult(ever=self._ever_t is not None, final=self._now, first_success_t=self._ever_t)


def dropped_object(env) -> str | None:
    """The first task object that started off the floor and now lies on it (below 8 cm, or
    touching the floor, as a drill on its side does at 11 cm), or None."""
    m, d = env.model, env.data
    floor = mj_id(m, "geom", "floor")
    for obj in env.scene.task.objects:
        entity = env.scene.entities[obj.name]
        body = entity.body_id
        if env.initial_xpos[body][2] <= 0.2:
            continue
        bodies = set(int(b) for b in entity.subtree_body_ids)
        on_floor = any(
            floor in (c.geom1, c.geom2) and bodies & {int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])}
            for c in d.contact[: d.ncon]
        )
        if d.xpos[body][2] < 0.08 or on_floor:
            return obj.name
    return None
