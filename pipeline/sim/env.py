"""A small environment API over a compiled scene: reset(seed), step, contacts, render."""

from __future__ import annotations

import time
from dataclasses import dataclass

import mujoco
import numpy as np

from pipeline.sim.layout import PlanarPose, apply_entity_pose, sample_layout, sample_robot_pose
from pipeline.sim.scene import Scene
from pipeline.spatial import yaw_quat


@dataclass
class Contact:
    geom1: str
    geom2: str
    body1: str
    body2: str
    pos: np.ndarray
    normal_force: float


@dataclass
class ResetInfo:
    seed: int
    layout: dict[str, PlanarPose]
    robot_pose: PlanarPose


class SimEnv:
    """Physics of one scene. Controls are raw actuator inputs (29 joint torques, then the
    two palm adhesion signals); controllers in ``pipeline.control`` produce them."""

    def __init__(self, scene: Scene):
        self.scene = scene
        self.model = scene.model
        self.data = mujoco.MjData(self.model)
        self._renderers: dict[tuple[int, int], mujoco.Renderer] = {}
        self._static_home = (self.model.body_pos.copy(), self.model.body_quat.copy())
        self.initial_qpos = self.data.qpos.copy()
        self.last_reset: ResetInfo | None = None
        self.physics_wall_s = 0.0  # wall time spent inside mj_step (for efficiency reports)

    @property
    def time(self) -> float:
        return float(self.data.time)

    def reset(self, seed: int | None = None) -> ResetInfo:
        """Sample the task's randomization with ``seed`` (``None``: the nominal layout)."""
        rng = None if seed is None else np.random.default_rng(seed)
        layout = sample_layout(self.scene.task, rng)
        robot_pose = sample_robot_pose(self.scene.task, rng)
        mujoco.mj_resetData(self.model, self.data)
        self.model.body_pos[:], self.model.body_quat[:] = self._static_home
        qpos = self.scene.home_qpos.copy()
        for name, pose in layout.items():
            self.set_entity_pose(qpos, name, pose)
        r = self.scene.robot
        a = r.base_qpos_adr
        qpos[a : a + 2] = robot_pose.pos[:2]
        qpos[a + 3 : a + 7] = yaw_quat(robot_pose.yaw)
        noise = self.scene.task.robot.joint_noise
        if rng is not None and noise > 0:
            qpos[r.qpos_adr] += rng.uniform(-noise, noise, size=len(r.qpos_adr))
        self.data.qpos[:] = qpos
        mujoco.mj_forward(self.model, self.data)
        self.initial_qpos = self.data.qpos.copy()
        self.initial_xpos = self.data.xpos.copy()
        self.last_reset = ResetInfo(seed=seed if seed is not None else -1, layout=layout, robot_pose=robot_pose)
        return self.last_reset

    def set_entity_pose(self, qpos: np.ndarray, name: str, pose: PlanarPose) -> None:
        apply_entity_pose(self.scene, qpos, name, pose)

    def step(self, ctrl: np.ndarray | None = None, n: int = 1) -> None:
        if ctrl is not None:
            self.data.ctrl[:] = ctrl
        t0 = time.perf_counter()
        mujoco.mj_step(self.model, self.data, nstep=n)
        self.physics_wall_s += time.perf_counter() - t0

    def contacts(self) -> list[Contact]:
        m, d = self.model, self.data
        force = np.zeros(6)
        out = []
        for i in range(d.ncon):
            c = d.contact[i]
            mujoco.mj_contactForce(m, d, i, force)
            b1, b2 = m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]
            out.append(
                Contact(
                    geom1=m.geom(c.geom1).name,
                    geom2=m.geom(c.geom2).name,
                    body1=m.body(b1).name,
                    body2=m.body(b2).name,
                    pos=c.pos.copy(),
                    normal_force=float(force[0]),
                )
            )
        return out

    def render(self, camera: str, width: int, height: int) -> np.ndarray:
        """RGB uint8 [height, width, 3] from a named camera (needs MUJOCO_GL=egl headless)."""
        key = (width, height)
        if key not in self._renderers:
            self._renderers[key] = mujoco.Renderer(self.model, height=height, width=width)
        renderer = self._renderers[key]
        renderer.update_scene(self.data, camera=camera)
        return renderer.render()

    def close(self) -> None:
        for r in self._renderers.values():
            r.close()
        self._renderers.clear()
