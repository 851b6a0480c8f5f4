"""The facade's contact rule: a robot body against a task entity ends a motion as "collided",
unless the robot body is meant to touch (``contact_bodies``, the hands) or, while a hand
grasps, carries what it touches (``carry_contact_bodies`` against a task object). Held as
per-body masks (it is evaluated on every control tick) and, for a collision checker, as the
equivalent ``allowed`` matrices of its sphere model."""

from __future__ import annotations

import mujoco
import numpy as np

from pipeline.control.facade.config import FacadeConfig
from pipeline.spatial import id_mask, mj_id


class ContactRule:
    """The contact rule of one scene.

    Args:
        scene: the built scene (its robot and task entities).
        cfg: ``conf/control/facade`` (``contact_bodies``, ``carry_contact_bodies``).
    """

    def __init__(self, scene, cfg: FacadeConfig):
        m = scene.model
        self.model = m
        where = "conf/control/facade"
        self.touch_ok = {mj_id(m, "body", b, where=f"{where}: contact_bodies") for b in cfg.contact_bodies}
        self.carry_ok = {mj_id(m, "body", b, where=f"{where}: carry_contact_bodies") for b in cfg.carry_contact_bodies}
        self.entity_bodies = {b for e in scene.entities.values() for b in e.subtree_body_ids}
        self.object_bodies = {
            b for e in scene.entities.values() if e.free_qpos_adr is not None for b in e.subtree_body_ids
        }
        nb = m.nbody
        self._robot = id_mask(nb, scene.robot.body_ids.tolist())
        self._entity = id_mask(nb, self.entity_bodies)
        self._object = id_mask(nb, self.object_bodies)
        self._touch_ok = id_mask(nb, self.touch_ok)
        self._carry_ok = id_mask(nb, self.carry_ok)

    def unexpected(self, data: mujoco.MjData, grasp: np.ndarray) -> str:
        """The first contact in ``data`` the rule forbids under the ``grasp`` signals (a hand
        grasps while its signal is on), as "<robot body> touched <entity body>"; "" when there
        is none."""
        m, d = self.model, data
        if d.ncon == 0:
            return ""
        carrying = bool(np.any(grasp > 0))
        # Vectorised over the contacts (this runs every control tick).
        b = m.geom_bodyid[d.contact.geom[: d.ncon]]  # [ncon, 2]
        for rb, eb in ((b[:, 0], b[:, 1]), (b[:, 1], b[:, 0])):
            bad = self._robot[rb] & self._entity[eb] & ~self._touch_ok[rb]
            if carrying:
                bad &= ~(self._object[eb] & self._carry_ok[rb])  # a carried object rests on the forearms
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                return f"{m.body(int(rb[i])).name} touched {m.body(int(eb[i])).name}"
        return ""

    def checker_rules(self, checker) -> tuple[np.ndarray, np.ndarray]:
        """The rule as ``allowed`` matrices of ``checker`` (a ``CollisionChecker`` of the
        scene): with free hands, and while carrying. Hands on a box are then contacts, not
        collisions."""
        hands = (self.touch_ok, self.entity_bodies)
        free = checker.contact_rules(self.entity_bodies, [hands])
        carrying = checker.contact_rules(self.entity_bodies, [hands, (self.carry_ok, self.object_bodies)])
        return free, carrying
