"""source_demo (npz import) -> annotate_skills on a kinematic motion with known phases:
the robot glides to the table, reaches the box sides, lifts it, lets go."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest

from pipeline.artifacts.mcap_episode import read_episode
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.control.ik.solver import PalmTarget, WholeBodyIK
from pipeline.robot.action import UPPER_BODY_JOINTS
from pipeline.sim.env import SimEnv
from pipeline.sources.npz_motion import Motion, save_motion
from pipeline.task.dag import SkillGraphError
from stages import annotate_skills, source_demo
from tests.conftest import load_config

APPROACH, TOUCH, LIFT, RELEASE, END = 130, 180, 240, 270, 300


def _lerp(a, b, s):
    return a + (b - a) * np.clip(s, 0.0, 1.0)


def lift_motion(scene, ik) -> Motion:
    env = SimEnv(scene)
    env.reset(None)
    r, m = scene.robot, scene.model
    home = env.data.qpos.copy()
    box = scene.entities["box"]
    box0 = home[box.free_qpos_adr : box.free_qpos_adr + 3].copy()
    stance = home.copy()
    stance[r.base_qpos_adr] = box0[0] - 0.40  # within reach of the balanced IK
    side = np.array([0.0, 0.18, 0.0])

    def grasp(q, dz, gap):
        targets = [
            PalmTarget("left_palm", box0 + side + [0, gap, dz]),
            PalmTarget("right_palm", box0 - side - [0, gap, -dz]),
        ]
        sol = ik.solve(q, targets)
        assert sol.success, sol.reason
        return sol.qpos

    pre = grasp(stance, 0.0, 0.08)
    # The glide ends in the reach's balance (the pelvis shifted back over the feet) with the
    # arms still hanging: during the reach only the arms move, as the labels say.
    upper = [r.qpos_adr[r.joint_names.index(j)] for j in UPPER_BODY_JOINTS]
    stance = pre.copy()
    stance[upper] = home[upper]
    touch = grasp(pre, 0.0, 0.0)
    lifted = grasp(touch, 0.15, 0.0)
    let_go = grasp(lifted, 0.15, 0.08)
    data = mujoco.MjData(m)
    frames = []
    for k in range(END):
        if k < 20:
            q = home
        elif k < 120:
            q = _lerp(home, stance, (k - 20) / 100)
        elif k < APPROACH:
            q = stance
        elif k < TOUCH:
            q = _lerp(stance, touch, (k - APPROACH) / (TOUCH - APPROACH))
        elif k < LIFT:
            q = _lerp(touch, lifted, (k - TOUCH) / (LIFT - TOUCH))
        elif k < RELEASE:
            q = _lerp(lifted, let_go, (k - LIFT) / (RELEASE - LIFT))
        else:
            q = let_go
        frames.append(np.array(q, copy=True))
    names, bodies = list(r.joint_names), [m.body(b).name for b in r.body_ids]
    T, B = len(frames), len(bodies)
    out = Motion(
        50.0,
        np.zeros((T, 36)),
        np.zeros((T, 35)),
        np.zeros((T, B, 3)),
        np.zeros((T, B, 4)),
        np.zeros((T, B, 3)),
        np.zeros((T, B, 3)),
        names,
        bodies,
        np.zeros((T, 3)),
        np.zeros((T, 4)),
    )
    a = r.base_qpos_adr
    for k, q in enumerate(frames):
        box_pos = box0 + [0, 0, 0.15 * np.clip((k - TOUCH) / (LIFT - TOUCH), 0, 1)]
        data.qpos[:] = q
        mujoco.mj_kinematics(m, data)
        out.joint_pos[k] = np.concatenate([q[a : a + 7], q[r.qpos_adr]])
        out.body_pos_w[k], out.body_quat_w[k] = data.xpos[r.body_ids], data.xquat[r.body_ids]
        out.object_pos_w[k], out.object_quat_w[k] = box_pos, q[box.free_qpos_adr + 3 : box.free_qpos_adr + 7]
    return out


@pytest.fixture(scope="module")
def motion_file(scenes, tmp_path_factory):
    cfg, scene = scenes("box_lift")
    path = tmp_path_factory.mktemp("motion") / "lift.npz"
    save_motion(path, lift_motion(scene, WholeBodyIK(scene, cfg.control.ik, cfg.robot)))
    return path


def test_import_then_annotate_finds_the_phases(motion_file, tmp_path):
    cfg = load_config(
        "task=box_lift", "source_demo.kind=npz", f"source_demo.path={motion_file}", "source_demo.object=box"
    )
    paths = ArtifactPaths(tmp_path, "box_lift")
    source_demo.run(cfg, paths)
    assert json.loads(paths.source.metrics.read_text())["kinematic"] is True
    annotate_skills.run(cfg, paths)
    doc = json.loads(paths.annotate_skills.skills.read_text())
    (skill,) = doc["skills"]
    assert skill["name"] == "lift_box" and skill["object"] == "box"
    assert abs(skill["approach_start"] - APPROACH) <= 2, skill  # not the glide: hands were at rest
    assert APPROACH < skill["contact_onset"] <= TOUCH + 1
    assert LIFT <= skill["release"] < RELEASE  # the palms part from the box during the release
    poses = np.array(skill["ee_poses_in_object"]["left_palm"])
    assert poses.shape == (skill["frame_range"][1] - skill["frame_range"][0] + 1, 7)
    # While held, the palm is fixed in the box's frame (the box moves with the hands).
    held = poses[TOUCH - skill["approach_start"] : LIFT - skill["approach_start"]]
    assert np.ptp(held[:, :3], axis=0).max() < 0.02
    assert doc["object_motion"]["box"] and doc["object_motion"]["box"][0][0] >= TOUCH - 1
    events = [e for e in read_episode(paths.annotate_skills.episode).events if e.topic == "/skills"]
    assert [e.payload["event"] for e in events] == ["approach_start", "contact_onset", "release"]


def test_annotation_override_and_missing_skill(motion_file, tmp_path):
    cfg = load_config(
        "task=box_lift",
        "source_demo.kind=npz",
        f"source_demo.path={motion_file}",
        "source_demo.object=box",
        "+annotate_skills.overrides.lift_box.release.shift=-3",
    )
    paths = ArtifactPaths(tmp_path, "box_lift")
    source_demo.run(cfg, paths)
    annotate_skills.run(cfg, paths)
    (skill,) = json.loads(paths.annotate_skills.skills.read_text())["skills"]
    assert skill["automatic"]["release"] is False
    cfg.annotate_skills.contact_dist_kinematic = -1.0  # nothing ever counts as contact
    with pytest.raises(SkillGraphError, match="skill 'lift_box' never happens"):
        annotate_skills.run(cfg, paths)


@pytest.mark.parametrize("task", ["box_lift", "push_button"])
def test_scripted_demo_succeeds_and_annotation_matches_mujoco_contacts(task, tmp_path):
    """The scripted source demo succeeds in physics; annotation finds MuJoCo's contact onset
    and release within 3 frames and the script's approach start within 5 (50 Hz)."""
    from benchmarks.source_demos import TOLERANCE, demo_report

    report = demo_report(task, tmp_path, profile="smoke")
    assert report["success"], report
    for skill, errors in report["errors_frames"].items():
        for key, err in errors.items():
            assert abs(err) <= TOLERANCE[key], (skill, key, report)
