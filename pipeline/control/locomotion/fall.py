"""Fall detection: a robot body other than the feet touches the floor, or the pelvis is low."""

from __future__ import annotations

import numpy as np

from pipeline.control.locomotion.config import FallConfig
from pipeline.sim.scene import Scene
from pipeline.spatial import mj_id

FLOOR_GEOM = "floor"


class FallDetector:
    """Checks one ``MjData`` against the fall rule; cheap enough to run at the control rate.

    Args:
        scene: the compiled scene (its floor geom is named ``floor``).
        cfg: pelvis threshold and the bodies allowed on the floor.
    """

    def __init__(self, scene: Scene, cfg: FallConfig):
        model, robot = scene.model, scene.robot
        self.min_pelvis_height = cfg.min_pelvis_height
        self.base_z = robot.base_qpos_adr + 2
        self.floor = mj_id(model, "geom", FLOOR_GEOM)
        allowed = set()
        for name in cfg.foot_bodies:
            allowed.add(mj_id(model, "body", name, where="conf/control/locomotion: fall.foot_bodies"))
        robot_bodies = set(robot.body_ids.tolist()) - allowed
        # geoms whose contact with the floor is a fall
        self._forbidden = np.zeros(model.ngeom, dtype=bool)
        for g in range(model.ngeom):
            if model.geom_bodyid[g] in robot_bodies:
                self._forbidden[g] = True
        self._body_names = [model.body(model.geom_bodyid[g]).name for g in range(model.ngeom)]

    def check(self, data) -> str | None:
        """The reason the robot counts as fallen, or ``None``."""
        z = float(data.qpos[self.base_z])
        if z < self.min_pelvis_height:
            return f"pelvis at {z:.3f} m, below {self.min_pelvis_height} m"
        if data.ncon == 0:
            return None
        geoms = data.contact.geom[: data.ncon]
        for g1, g2 in geoms[(geoms[:, 0] == self.floor) | (geoms[:, 1] == self.floor)]:
            other = g2 if g1 == self.floor else g1
            if self._forbidden[other]:
                return f"{self._body_names[other]} touches the floor"
        return None
