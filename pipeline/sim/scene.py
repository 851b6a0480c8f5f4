"""Scene assembly: robot + task -> one compiled MuJoCo model, with name indices."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import mujoco
import numpy as np

from pipeline.errors import ConfigError
from pipeline.paths import PROJECT_ROOT
from pipeline.robot.config import RobotConfig
from pipeline.robot.model import model_files_hash
from pipeline.sim.config import SimConfig
from pipeline.sim.robot_spec import hinge_joints, load_robot_spec
from pipeline.sim.task_spec import add_entities, add_floor
from pipeline.spatial import mj_id
from pipeline.task.schema import TaskConfig

INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
}


@dataclass
class RobotIndex:
    """Where the robot lives in the compiled model."""

    joint_names: list[str]  # the 29 hinges, MJCF order
    qpos_adr: np.ndarray  # qpos address per hinge
    dof_adr: np.ndarray  # qvel address per hinge
    motor_ids: np.ndarray  # actuator id per hinge
    adhesion_ids: dict[str, int]  # side -> actuator id
    palm_site_ids: dict[str, int]
    body_ids: np.ndarray  # every robot body (pelvis subtree)
    base_body: int
    base_qpos_adr: int  # free joint: pos (3) + quat wxyz (4)
    base_dof_adr: int
    stand_base_z: float  # base height that puts the soles on the floor in the home pose


@dataclass
class EntityIndex:
    name: str
    body_id: int
    free_qpos_adr: int | None  # objects only
    free_dof_adr: int | None
    subtree_body_ids: list[int] = field(default_factory=list)


@dataclass
class Scene:
    model: mujoco.MjModel
    xml: str
    model_hash: str
    robot: RobotIndex
    entities: dict[str, EntityIndex]
    task: TaskConfig
    robot_cfg: RobotConfig
    sim_cfg: SimConfig
    home_qpos: np.ndarray  # full qpos: robot home pose (+ task start joints), entities nominal


def build_scene(robot: RobotConfig, task: TaskConfig, sim: SimConfig) -> Scene:
    """Compile robot + task into one model. Errors name the task file and entry."""
    where = f"tasks/{task.name}.yaml"
    spec = load_robot_spec(robot)
    spec.modelname = f"{robot.name}_{task.name}"
    spec.option.timestep = 1.0 / sim.physics_hz
    spec.option.integrator = INTEGRATORS[sim.integrator]
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 960
    spec.visual.quality.offsamples = sim.render_samples
    add_floor(spec, sim.floor_friction)
    robot_names = {b.name for b in spec.bodies}
    for entity in [*task.fixtures, *task.objects]:
        for name in [entity.name, *(b.name for b in entity.bodies)]:
            if name in robot_names:
                raise ConfigError(f"{where}: entity or body name '{name}' is already a robot body")
            robot_names.add(name)
    add_entities(spec, task, where)
    joint_names = [j.name for j in hinge_joints(spec) if not _is_task_joint(j.name, task)]
    try:
        model = spec.compile()
    except ValueError as exc:
        raise ConfigError(f"{where}: scene does not compile: {str(exc).splitlines()[0]}") from exc
    xml = spec.to_xml()
    # Paths inside the XML (the mesh cache) depend on where the project lives; the hash must
    # not (a DVC experiment runs in another folder). File contents are hashed separately.
    portable = xml.replace(str(PROJECT_ROOT), "<project>")
    digest = hashlib.sha256((portable + model_files_hash(robot)).encode()).hexdigest()
    robot_index = _index_robot(model, robot, joint_names)
    entities = _index_entities(model, task)
    home = _home_qpos(model, robot, robot_index)
    _apply_start_joints(home, task, robot_index, where)
    return Scene(model, xml, digest, robot_index, entities, task, robot, sim, home)


def _is_task_joint(name: str, task: TaskConfig) -> bool:
    return any(b.joint is not None and b.joint.name == name for e in [*task.fixtures, *task.objects] for b in e.bodies)


def _id(model, kind: str, name: str) -> int:
    return mj_id(model, kind, name, where="conf/robot")


def _index_robot(model, robot: RobotConfig, joint_names: list[str]) -> RobotIndex:
    jids = [_id(model, "joint", n) for n in joint_names]
    base = _id(model, "body", "pelvis")
    free = model.body_jntadr[base]
    bodies = [b for b in range(model.nbody) if _is_descendant(model, b, base)]
    return RobotIndex(
        joint_names=joint_names,
        qpos_adr=np.array([model.jnt_qposadr[j] for j in jids]),
        dof_adr=np.array([model.jnt_dofadr[j] for j in jids]),
        motor_ids=np.array([_id(model, "actuator", n) for n in joint_names]),
        adhesion_ids={side: _id(model, "actuator", f"{side}_adhesion") for side in robot.hands.adhesion_bodies},
        palm_site_ids={side: _id(model, "site", s) for side, s in robot.hands.palm_sites.items()},
        body_ids=np.array(bodies),
        base_body=base,
        base_qpos_adr=int(model.jnt_qposadr[free]),
        base_dof_adr=int(model.jnt_dofadr[free]),
        stand_base_z=0.0,
    )


def _is_descendant(model, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = model.body_parentid[body]
    return root == 0


def _index_entities(model, task: TaskConfig) -> dict[str, EntityIndex]:
    out = {}
    for entity in [*task.fixtures, *task.objects]:
        bid = mj_id(model, "body", entity.name)
        jnt = model.body_jntadr[bid]
        is_free = jnt >= 0 and model.jnt_type[jnt] == mujoco.mjtJoint.mjJNT_FREE
        out[entity.name] = EntityIndex(
            name=entity.name,
            body_id=bid,
            free_qpos_adr=int(model.jnt_qposadr[jnt]) if is_free else None,
            free_dof_adr=int(model.jnt_dofadr[jnt]) if is_free else None,
            subtree_body_ids=[b for b in range(model.nbody) if _is_descendant(model, b, bid)],
        )
    return out


def _home_qpos(model, robot: RobotConfig, index: RobotIndex) -> np.ndarray:
    """Home joint angles, with the base lowered until the lowest sole corner touches the floor."""
    unknown = set(robot.home) - set(index.joint_names)
    if unknown:
        raise ConfigError(f"conf/robot: home: unknown joints {sorted(unknown)}")
    qpos = model.qpos0.copy()
    for name, value in robot.home.items():
        qpos[index.qpos_adr[index.joint_names.index(name)]] = value
    a = index.base_qpos_adr
    qpos[a : a + 3] = [0.0, 0.0, robot.base_height]
    qpos[a + 3 : a + 7] = [1.0, 0.0, 0.0, 0.0]
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    lowest = np.inf
    robot_bodies = set(index.body_ids.tolist())
    for g in range(model.ngeom):
        if model.geom_bodyid[g] in robot_bodies and model.geom_contype[g]:
            lowest = min(lowest, _geom_lowest_z(model, data, g))
    index.stand_base_z = float(robot.base_height - lowest + 5e-4)
    qpos[a + 2] = index.stand_base_z
    return qpos


def _apply_start_joints(qpos: np.ndarray, task: TaskConfig, index: RobotIndex, where: str) -> None:
    """The task's start angles (``robot.joints``) replace the robot's home angles."""
    for name, value in task.robot.joints.items():
        if name not in index.joint_names:
            raise ConfigError(f"{where}: robot.joints: unknown robot joint '{name}'")
        qpos[index.qpos_adr[index.joint_names.index(name)]] = value


def _geom_lowest_z(model, data, g: int) -> float:
    pos, mat, size = data.geom_xpos[g], data.geom_xmat[g].reshape(3, 3), model.geom_size[g]
    t = model.geom_type[g]
    if t == mujoco.mjtGeom.mjGEOM_BOX:
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        return float(np.min((corners * size) @ mat.T, axis=0)[2] + pos[2])
    if t == mujoco.mjtGeom.mjGEOM_SPHERE:
        return float(pos[2] - size[0])
    if t in (mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_CYLINDER):
        axis_z = abs(mat[2, 2]) * size[1]
        return float(pos[2] - axis_z - size[0])
    return float(pos[2] - model.geom_rbound[g])
