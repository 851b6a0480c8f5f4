"""The G1 as an MjSpec: stock MJCF plus actuators, box soles, palm adhesion, placo frames,
cameras and decimated visual meshes."""

from __future__ import annotations

import re

import mujoco
import numpy as np

from pipeline.errors import ConfigError
from pipeline.paths import resolve
from pipeline.robot.config import RobotConfig
from pipeline.robot.model import mjcf_path, model_dir
from pipeline.sim.meshes import decimated_mesh

MESH_CACHE = "assets/cache/meshes"


def match_group(name: str, groups, what: str):
    """First group whose ``joints`` regex fully matches ``name``."""
    for group in groups:
        if re.fullmatch(group.joints, name):
            return group
    raise ConfigError(f"conf/robot: joint '{name}' matches no entry of '{what}'")


def hinge_joints(spec: mujoco.MjSpec) -> list:
    return [j for j in spec.joints if j.type == mujoco.mjtJoint.mjJNT_HINGE]


def load_robot_spec(robot: RobotConfig) -> mujoco.MjSpec:
    spec = mujoco.MjSpec.from_file(str(mjcf_path(robot)))
    _add_motors(spec, robot)
    if robot.feet.box_soles:
        _add_box_soles(spec, robot)
    _add_adhesion(spec, robot)
    _add_sites(spec, robot)
    _add_cameras(spec, robot)
    _decimate_meshes(spec, robot)
    return spec


def _add_motors(spec: mujoco.MjSpec, robot: RobotConfig) -> None:
    """Torque motors on every hinge, limited to the G1's effort; controllers choose PD or
    torque on top of them."""
    for joint in hinge_joints(spec):
        group = match_group(joint.name, robot.actuators, "actuators")
        joint.armature = group.armature
        act = spec.add_actuator(name=joint.name, target=joint.name)
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        act.set_to_motor()
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.ctrlrange = [-group.effort, group.effort]


def _add_box_soles(spec: mujoco.MjSpec, robot: RobotConfig) -> None:
    feet = robot.feet
    for side in ("left", "right"):
        body = spec.body(f"{side}_ankle_roll_link")
        for geom in list(body.geoms):
            if geom.type == mujoco.mjtGeom.mjGEOM_CAPSULE and geom.contype:
                spec.delete(geom)
        body.add_geom(
            name=f"{side}_sole",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=np.asarray(feet.sole_size) / 2.0,
            pos=feet.sole_offset,
            friction=feet.friction,
            group=3,
            contype=1,
            conaffinity=1,
            rgba=[0.2, 0.6, 0.2, 0.3],
        )


def _add_adhesion(spec: mujoco.MjSpec, robot: RobotConfig) -> None:
    for side, body in robot.hands.adhesion_bodies.items():
        act = spec.add_actuator(name=f"{side}_adhesion", target=body)
        act.trntype = mujoco.mjtTrn.mjTRN_BODY
        act.set_to_adhesion(gain=robot.hands.adhesion_gain)
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.ctrlrange = [0.0, 1.0]


def _add_sites(spec: mujoco.MjSpec, robot: RobotConfig) -> None:
    for name, site in robot.placo_sites.items():
        spec.body(site.body).add_site(name=name, pos=site.pos, size=[0.01, 0.01, 0.01], group=5)


def _add_cameras(spec: mujoco.MjSpec, robot: RobotConfig) -> None:
    for name, cam in robot.cameras.items():
        parent = spec.body(cam.body) if cam.body else spec.worldbody
        camera = parent.add_camera(name=name, pos=cam.pos, fovy=cam.fovy)
        if cam.xyaxes is not None:
            camera.alt.type = mujoco.mjtOrientation.mjORIENTATION_XYAXES
            camera.alt.xyaxes = cam.xyaxes
        if cam.target_body is not None:
            camera.mode = mujoco.mjtCamLight.mjCAMLIGHT_TARGETBODY
            camera.targetbody = cam.target_body


def _decimate_meshes(spec: mujoco.MjSpec, robot: RobotConfig) -> None:
    source_dir = model_dir(robot) / spec.meshdir
    cache = resolve(MESH_CACHE)
    reduction = robot.render.decimate_target_reduction
    for mesh in spec.meshes:
        mesh.file = str(decimated_mesh(source_dir / mesh.file, cache, reduction))
    spec.meshdir = ""
