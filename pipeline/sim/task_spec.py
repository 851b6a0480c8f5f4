"""Task fixtures and objects as MjSpec bodies (placed at their nominal poses)."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from pipeline.errors import ConfigError
from pipeline.paths import TASKS_DIR
from pipeline.spatial import euler_deg_quat, yaw_quat
from pipeline.task.schema import BodySpec, EntitySpec, GeomSpec, TaskConfig

GEOM_TYPES = {
    "box": mujoco.mjtGeom.mjGEOM_BOX,
    "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
    "capsule": mujoco.mjtGeom.mjGEOM_CAPSULE,
    "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
    "ellipsoid": mujoco.mjtGeom.mjGEOM_ELLIPSOID,
    "mesh": mujoco.mjtGeom.mjGEOM_MESH,
}
JOINT_TYPES = {"slide": mujoco.mjtJoint.mjJNT_SLIDE, "hinge": mujoco.mjtJoint.mjJNT_HINGE}


def add_floor(spec: mujoco.MjSpec, friction) -> None:
    spec.add_texture(
        name="floor_grid",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.32, 0.34, 0.36],
        rgb2=[0.42, 0.44, 0.46],
        width=256,
        height=256,
    )
    # No reflectance: a mirror floor renders the scene twice (llvmpipe is triangle-bound).
    mat = spec.add_material(name="floor_grid", texrepeat=[8, 8])
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor_grid"
    spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0, 0, 0.05],
        friction=friction,
        material="floor_grid",
    )
    spec.worldbody.add_light(
        name="sun",
        pos=[0, 0, 4],
        dir=[0.3, 0.2, -1.0],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        castshadow=False,
    )


def add_entities(spec: mujoco.MjSpec, task: TaskConfig, where: str) -> None:
    for i, entity in enumerate(task.fixtures):
        _add_entity(spec, entity, free=False, where=f"{where}: fixtures[{i}]")
    for i, entity in enumerate(task.objects):
        _add_entity(spec, entity, free=True, where=f"{where}: objects[{i}]")


def _add_entity(spec: mujoco.MjSpec, entity: EntitySpec, free: bool, where: str) -> None:
    body = spec.worldbody.add_body(
        name=entity.name,
        pos=entity.placement.pos,
        quat=yaw_quat(math.radians(entity.placement.yaw_deg)),
    )
    if free:
        body.add_freejoint(name=f"{entity.name}/free")
    _add_geoms(spec, body, entity.name, entity.geoms, entity, entity.mass, f"{where} ({entity.name})")
    for site in entity.sites:
        body.add_site(name=f"{entity.name}/{site.name}", pos=site.pos, size=[0.01] * 3, group=5)
    for j, child in enumerate(entity.bodies):
        _add_child(spec, body, child, entity, f"{where}.bodies[{j}] ({child.name})")
    if free and not entity.geoms:
        raise ConfigError(f"{where} ({entity.name}): an object needs at least one geom")


def _add_child(spec, parent, child: BodySpec, entity: EntitySpec, where: str) -> None:
    body = parent.add_body(name=child.name, pos=child.pos, quat=euler_deg_quat(child.euler_deg))
    if child.joint is not None:
        jt = child.joint
        body.add_joint(
            name=jt.name,
            type=JOINT_TYPES[jt.type],
            axis=jt.axis,
            range=jt.range,
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            stiffness=jt.stiffness,
            springref=jt.springref,
            damping=jt.damping,
        )
    _add_geoms(spec, body, child.name, child.geoms, entity, child.mass, where)
    for site in child.sites:
        body.add_site(name=f"{child.name}/{site.name}", pos=site.pos, size=[0.01] * 3, group=5)


def _volume(g: GeomSpec) -> float:
    s = g.size
    if g.type == "box":
        return 8.0 * s[0] * s[1] * s[2]
    if g.type == "sphere":
        return 4.0 / 3.0 * math.pi * s[0] ** 3
    if g.type == "ellipsoid":
        return 4.0 / 3.0 * math.pi * s[0] * s[1] * s[2]
    if g.type == "cylinder":
        return math.pi * s[0] ** 2 * 2.0 * s[1]
    if g.type == "capsule":
        return math.pi * s[0] ** 2 * (2.0 * s[1] + 4.0 / 3.0 * s[0])
    return 0.0


def _add_geoms(spec, body, owner: str, geoms, entity: EntitySpec, mass, where: str) -> None:
    solid = [g for g in geoms if g.collide]
    total = sum(_volume(g) for g in solid)
    for k, g in enumerate(geoms):
        gw = f"{where}.geoms[{k}]"
        kwargs = dict(
            name=f"{owner}/{g.name}",
            type=GEOM_TYPES[g.type],
            pos=g.pos,
            quat=euler_deg_quat(g.euler_deg),
            rgba=g.rgba,
            friction=g.friction if g.friction is not None else entity.friction,
            condim=entity.condim,
            contype=1 if g.collide else 0,
            conaffinity=1 if g.collide else 0,
            group=0 if g.collide else 1,
            priority=g.priority,
        )
        if g.type == "mesh":
            if g.mesh is None:
                raise ConfigError(f"{gw}: a mesh geom needs 'mesh' (a file in tasks/)")
            path = TASKS_DIR / g.mesh
            if not path.exists():
                raise ConfigError(f"{gw}: mesh file {path} not found")
            mesh_name = f"{owner}/{g.name}"
            spec.add_mesh(name=mesh_name, file=str(path))
            kwargs["meshname"] = mesh_name
        else:
            kwargs["size"] = list(g.size) + [0.0] * (3 - len(g.size))
        if entity.solimp is not None:
            kwargs["solimp"] = list(entity.solimp)
        if not g.collide:
            kwargs["density"] = 0.0
        elif mass is not None and total > 0:
            kwargs["mass"] = mass * _volume(g) / total
        else:
            kwargs["density"] = entity.density
        body.add_geom(**kwargs)
    if mass is not None and total == 0 and geoms:
        raise ConfigError(f"{where}: 'mass' needs primitive collision geoms (use density for meshes)")
    if not geoms and mass is not None:
        body.mass = mass
        body.inertia = np.full(3, 1e-4)
