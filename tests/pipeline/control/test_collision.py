"""Sphere collision model: coverage of fitted spheres, the cache, checks against the box_lift
scene (home pose, an arm through the table, allowed and shrunk contacts), paths, and agreement
with MuJoCo's own contact detection."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest
import trimesh

from pipeline.control.collision import checker_for_scene
from pipeline.control.collision.cache import ArrayCache
from pipeline.control.collision.fitting import fit_spheres
from pipeline.control.collision.geometry import mesh_shape, primitive_shape
from pipeline.control.collision.model import build_sphere_model, fit_settings
from tests.conftest import load_config

G = mujoco.mjtGeom
RIGHT_ARM = ["right_elbow_link", "right_wrist_pitch_link", "right_wrist_yaw_link"]


@pytest.fixture(scope="module")
def cfg():
    return load_config("task=box_lift", "profile=smoke")


@pytest.fixture(scope="module")
def world(cfg):
    from pipeline.sim.env import SimEnv
    from pipeline.sim.scene import build_scene

    scene = build_scene(cfg.robot, cfg.task, cfg.sim)
    env = SimEnv(scene)
    env.reset(None)
    return scene, env, checker_for_scene(scene, cfg.control.collision, env.data)


def _union_distance(points, centres, radii):
    return np.min(np.linalg.norm(points[:, None] - centres[None], axis=2) - radii[None], axis=1)


def _check_cover(shape_points, inside_distance, centres, radii, settings, chord=0.0):
    """Every sampled point lies inside the union; no sphere pokes out by more than the margin."""
    assert _union_distance(shape_points, centres, radii).max() <= 0.0
    overshoot = radii - inside_distance(centres)
    assert overshoot.max() <= settings.margin + chord + 1e-6


def test_spheres_cover_box_capsule_and_mesh(cfg):
    settings = fit_settings(cfg.control.collision)
    rng = np.random.default_rng(0)
    # Box: surface samples from trimesh plus interior points.
    half = np.array([0.09, 0.05, 0.02])
    c, r = fit_spheres(primitive_shape(G.mjGEOM_BOX, half), settings)
    surface, _ = trimesh.sample.sample_surface(trimesh.creation.box(extents=2 * half), 4000, seed=1)
    pts = np.vstack([surface, rng.uniform(-half, half, size=(1000, 3))])
    _check_cover(pts, lambda x: np.min(half - np.abs(x), axis=1), c, r, settings)
    # Capsule: points on the exact (curved) surface, not on its tessellation.
    radius, length = 0.035, 0.065
    shape = primitive_shape(G.mjGEOM_CAPSULE, [radius, length])
    c, r = fit_spheres(shape, settings)
    axis_pt = np.c_[np.zeros((3000, 2)), rng.uniform(-length, length, 3000)]
    direction = rng.normal(size=(3000, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    pts = axis_pt + radius * direction * rng.choice([1.0, 0.5], size=(3000, 1))

    def capsule_inside(x):
        return radius - np.linalg.norm(x - np.c_[np.zeros((len(x), 2)), np.clip(x[:, 2], -length, length)], axis=1)

    _check_cover(pts, capsule_inside, c, r, settings, shape.chord)
    # Mesh: a skewed convex polyhedron (MuJoCo collides meshes as their convex hull).
    verts = rng.normal(size=(40, 3)) * [0.08, 0.04, 0.03] + [0.02, 0.0, 0.1]
    hull = trimesh.convex.convex_hull(verts)
    shape = mesh_shape(verts)
    c, r = fit_spheres(shape, settings)
    surface, _ = trimesh.sample.sample_surface(hull, 4000, seed=2)
    _check_cover(surface, lambda x: np.min(shape.offsets - x @ shape.normals.T, axis=1), c, r, settings)


def test_second_build_hits_the_cache(cfg, tmp_path):
    xml = """<mujoco><worldbody><body name="b"><freejoint/>
      <geom type="box" size="0.05 0.04 0.03"/><geom type="capsule" size="0.02 0.04" pos="0 0 0.1"/>
    </body></worldbody></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    coll = dataclasses.replace(cfg.control.collision, cache_dir=str(tmp_path))
    first = ArrayCache(tmp_path)
    a = build_sphere_model(model, [1], coll, first)
    assert first.misses == 2 and first.hits == 0
    assert len(list(tmp_path.glob("geom-*.npz"))) == 2
    again = ArrayCache(tmp_path)
    b = build_sphere_model(model, [1], coll, again)
    assert again.misses == 0 and again.hits == 2
    np.testing.assert_array_equal(a.robot.centres, b.robot.centres)
    # Another margin is another key: a miss, not a stale hit.
    other = ArrayCache(tmp_path)
    build_sphere_model(model, [1], dataclasses.replace(coll, margin=0.02), other)
    assert other.misses == 2


def test_batched_kinematics_matches_mujoco(world):
    from pipeline.control.collision.kinematics import SMALL

    scene, env, checker = world
    m = scene.model
    rng = np.random.default_rng(3)
    n = SMALL + 4  # the numpy path (a small batch goes to mj_kinematics itself)
    q = np.tile(env.data.qpos, (n, 1))
    q[:, scene.robot.qpos_adr] = rng.uniform(-1.0, 1.0, size=(n, 29))
    q[:, 3:7] = rng.normal(size=(n, 4))
    q[:, 3:7] /= np.linalg.norm(q[:, 3:7], axis=1, keepdims=True)
    pos, rot = checker.fk.forward(q)
    small_pos, small_rot = checker.fk.forward(q[:2])
    np.testing.assert_allclose(small_pos, pos[:2], atol=1e-9)
    np.testing.assert_allclose(small_rot, rot[:2], atol=1e-9)
    data = mujoco.MjData(m)
    for i in range(len(q)):
        data.qpos[:] = q[i]
        mujoco.mj_kinematics(m, data)
        np.testing.assert_allclose(pos[i], data.xpos[checker.fk.bodies], atol=1e-9)
        np.testing.assert_allclose(rot[i], data.xmat[checker.fk.bodies].reshape(-1, 3, 3), atol=1e-9)


def _pose(scene, env, base_xyz, joints: dict[str, float]) -> np.ndarray:
    q = env.data.qpos.copy()
    a = scene.robot.base_qpos_adr
    q[a : a + 3] = base_xyz
    q[a + 3 : a + 7] = [1.0, 0.0, 0.0, 0.0]
    for name, value in joints.items():
        q[scene.robot.qpos_adr[scene.robot.joint_names.index(name)]] = value
    return q


def _robot_contacts(scene, qpos) -> list[tuple[str, str]]:
    m = scene.model
    data = mujoco.MjData(m)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(m, data)
    mujoco.mj_collision(m, data)
    robot = set(scene.robot.body_ids.tolist())
    out = []
    for c in data.contact[: data.ncon]:
        b1, b2 = m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]
        if (b1 in robot or b2 in robot) and "sole" not in m.geom(c.geom1).name + m.geom(c.geom2).name:
            out.append((m.body(b1).name, m.body(b2).name))
    return out


# Right arm pitched down over the table: the hand at table-top height, 0.29 m ahead.
REACH_DOWN = {"right_shoulder_pitch_joint": -0.3, "right_elbow_joint": 1.0}


def test_home_pose_is_free_with_the_feet_on_the_floor(world, cfg):
    scene, env, checker = world
    result = checker.check(env.data.qpos)
    assert not result.collides[0], result.reason(0)
    # The same pose without the floor permission: the (inflated) soles touch the floor.
    strict = dataclasses.replace(cfg.control.collision, floor_contact_bodies=[])
    from pipeline.control.collision.checker import CollisionChecker

    bare = CollisionChecker(scene.model, scene.robot.body_ids, strict, data=env.data)
    result = bare.check(env.data.qpos)
    assert result.collides[0] and result.pair(0)[1] == "floor"


def test_arm_through_the_table_is_flagged_with_the_pair(world):
    scene, env, checker = world
    q = _pose(scene, env, [1.51, -0.38, scene.robot.stand_base_z], REACH_DOWN)
    assert any("table" in b for pair in _robot_contacts(scene, q) for b in pair)  # MuJoCo agrees
    result = checker.check(q)
    assert result.collides[0]
    body, other = result.pair(0)
    assert body in RIGHT_ARM and other == "table/top", result.reason(0)
    assert result.min_distance[0] < -0.02
    # Allowing the right arm on the table clears it (nothing else touches).
    for link in RIGHT_ARM:
        checker.allow_contact(link, "table")
    try:
        assert not checker.check(q).collides[0]
    finally:
        checker.reset_contacts()


def test_shrinking_the_palm_lets_it_rest_on_the_box(world):
    scene, env, checker = world
    box_top = env.data.xpos[scene.entities["box"].body_id][2] + 0.1
    # Right forearm held level, hand over the box; lift the robot until the hand capsule is
    # 3 mm above the lid.
    level = {"right_shoulder_pitch_joint": 0.1, "right_shoulder_roll_joint": 0.0, "right_elbow_joint": -0.1}
    q = _pose(scene, env, [1.75 - 0.31, 0.139, scene.robot.stand_base_z], level)
    data = mujoco.MjData(scene.model)
    data.qpos[:] = q
    mujoco.mj_kinematics(scene.model, data)
    g = scene.model.geom("right_hand_collision").id
    half, radius = scene.model.geom_size[g][1], scene.model.geom_size[g][0]
    lowest = data.geom_xpos[g][2] - abs(data.geom_xmat[g][8]) * half - radius
    touch = q.copy()
    touch[scene.robot.base_qpos_adr + 2] += box_top + 0.003 - lowest
    deep = touch.copy()
    deep[scene.robot.base_qpos_adr + 2] -= 0.06
    assert not _robot_contacts(scene, touch) and _robot_contacts(scene, deep)
    before = checker.check(np.stack([touch, deep]))
    assert before.collides.all()
    assert before.pair(0)[0] in RIGHT_ARM and before.pair(0)[1] == "box/body"
    checker.shrink(RIGHT_ARM, 0.02, against="box")
    try:
        after = checker.check(np.stack([touch, deep]))
        assert not after.collides[0], after.reason(0)
        assert after.collides[1] and after.pair(1)[1] == "box/body"  # deep is still deep
    finally:
        checker.reset_contacts()


def test_contact_rules_replace_the_allowed_contacts_for_one_check(world):
    scene, env, checker = world
    m = scene.model
    # The right forearm through the box's near half: hand and elbow in the box.
    q = _pose(scene, env, [1.5, 0.139, scene.robot.stand_base_z], REACH_DOWN)
    assert checker.check(q).collides[0]
    box = set(scene.entities["box"].subtree_body_ids)
    arm = {m.body(n).id for n in RIGHT_ARM}
    own = checker.allowed.copy()
    hands = {m.body("right_wrist_yaw_link").id, m.body("right_wrist_pitch_link").id}
    hands_only = checker.check(q, checker.contact_rules(box, [(hands, box)]))
    assert hands_only.collides[0] and hands_only.pair(0)[0] == "right_elbow_link", hands_only.reason(0)
    assert not checker.check(q, checker.contact_rules(box, [(arm, box)])).collides[0]
    assert not checker.check(q, checker.contact_rules(set())).collides[0]  # nothing tested
    assert np.array_equal(own, checker.allowed)  # the checker's own state is untouched


def test_path_into_the_table_is_rejected_at_the_right_waypoint(world):
    scene, env, checker = world
    z = scene.robot.stand_base_z
    path = np.stack(
        [
            _pose(scene, env, [0.9, -0.38, z], {}),
            _pose(scene, env, [1.2, -0.38, z], REACH_DOWN),
            _pose(scene, env, [1.51, -0.38, z], REACH_DOWN),
            _pose(scene, env, [1.2, -0.38, z], {}),
        ]
    )
    result = checker.check_path(path)
    assert result.first_index == 2, result.reason()
    assert 1.0 < result.param <= 2.0
    assert len(result.samples) > len(path)  # interpolated
    free = checker.check_path(path[:2])
    assert free.first_index is None and not free.collides


def test_no_false_negatives_against_mujoco(world):
    scene, env, checker = world
    m = scene.model
    rng = np.random.default_rng(7)
    jids = [m.joint(n).id for n in scene.robot.joint_names]
    q = np.tile(env.data.qpos, (300, 1))
    q[:, scene.robot.qpos_adr] = rng.uniform(m.jnt_range[jids, 0], m.jnt_range[jids, 1], size=(300, 29))
    q[:, scene.robot.base_qpos_adr] = rng.uniform(0.8, 1.6, 300)  # up to the table and box
    q[:, scene.robot.base_qpos_adr + 1] = rng.uniform(-0.6, 0.6, 300)
    truth = np.array([bool(_robot_contacts(scene, qi)) for qi in q])
    result = checker.check(q)
    assert truth.mean() > 0.3
    missed = np.flatnonzero(truth & ~result.collides)
    assert not len(missed), [_robot_contacts(scene, q[i]) for i in missed[:3]]


def test_grid_borders_read_as_far(world):
    # DistanceGrid.nearest clips outside points to the border: every border cell must be pad.
    _, _, checker = world
    for grid in checker.grids:
        v = grid.values
        faces = [v[0], v[-1], v[:, 0], v[:, -1], v[:, :, 0], v[:, :, -1]]
        assert all(np.all(f == grid.pad) for f in faces)
        far = grid.origin + np.array([[-1.0, 0.0, 0.0], [0.0, 50.0, 0.0], [0.0, 0.0, -3.0]])
        np.testing.assert_array_equal(grid.nearest(far), np.full(3, grid.pad, dtype=np.float32))


def test_self_distances_bounded_by_a_limit_are_exact_below_it(world):
    # The world's least distance bounds the self check: below the limit the least self distance
    # (and its pair) is the unbounded one; above it the bounded result may only be larger.
    scene, env, checker = world
    m = scene.model
    rng = np.random.default_rng(11)
    jids = [m.joint(n).id for n in scene.robot.joint_names]
    q = np.tile(env.data.qpos, (400, 1))
    q[:, scene.robot.qpos_adr] = rng.uniform(m.jnt_range[jids, 0], m.jnt_range[jids, 1], size=(400, 29))
    c = checker.sphere_centres(q)
    centre = checker.clusters.centres(c)
    free, s1, s2 = checker.self_pairs.distances(c, centre)
    limit = rng.uniform(-0.03, 0.05, len(q)).astype(np.float32)
    bounded, b1, b2 = checker.self_pairs.distances(c, centre, limit=limit)
    below = free < limit
    assert below.sum() > 50 and (~below).sum() > 50
    np.testing.assert_array_equal(bounded[below], free[below])
    body = checker.spheres.robot.body  # the pair's bodies (mirror spheres may tie exactly)
    np.testing.assert_array_equal(body[b1[below]], body[s1[below]])
    np.testing.assert_array_equal(body[b2[below]], body[s2[below]])
    assert np.all(bounded >= free)
    assert (free < 0).sum() > 50  # the pose set self-collides often: the test has teeth
