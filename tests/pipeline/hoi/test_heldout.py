"""Held-out cases from a real episode (push_button's smoke source demo) and their scores: the
ground truth scored against itself is perfect, a copy moved 10 cm is off by exactly that."""

from __future__ import annotations

import copy
import shutil

import numpy as np
import pytest

from pipeline.artifacts.paths import ArtifactPaths
from pipeline.hoi.config import EpisodeSource
from pipeline.hoi.corpus import load_corpus
from pipeline.hoi.heldout import held_out_cases, mean_rows, score
from tests.conftest import load_config

TASK = "push_button"


@pytest.fixture(scope="module")
def case(annotated_root, tmp_path_factory):
    root = tmp_path_factory.mktemp("heldout")
    episodes = ArtifactPaths(root, TASK).scene_check.episodes
    episodes.mkdir(parents=True)
    shutil.copy(ArtifactPaths(annotated_root(TASK), TASK).source.episode, episodes / "episode_000000.mcap")
    cfg = load_config(f"task={TASK}", "profile=smoke")
    tc = cfg.train_dit
    corpus = load_corpus(root, [EpisodeSource(TASK, "scene_check")], tc.data, cfg.robot, cfg.sim)
    td = corpus[TASK]
    assert td.held_out_is_train and len(td.held_out) == 1
    (only,) = held_out_cases(td, tc)
    return only


def test_the_ground_truth_scores_perfectly(case):
    assert len(case.waypoint_t) == len(case.waypoint_xy) > 0 and case.query.prompt
    m = score(case, case.gt)
    for key in ("mpjpe_mm", "root_pos_error_m", "obj_pos_error_m", "final_target_error_m", "waypoint_xy_error_m"):
        assert m[key] == pytest.approx(0.0, abs=1e-6), key
    assert m["contact_f1"] == 1.0


def test_a_moved_motion_is_off_by_the_move(case):
    moved = copy.deepcopy(case.gt)
    shift = np.array([0.1, 0.0, 0.0])
    moved.root_pos = moved.root_pos + shift
    moved.keypoints = moved.keypoints + shift
    moved.obj_pos = moved.obj_pos + shift
    m = score(case, moved)
    assert m["mpjpe_mm"] == pytest.approx(100.0, abs=1e-3)
    assert m["root_pos_error_m"] == pytest.approx(0.1) and m["final_target_error_m"] == pytest.approx(0.1)
    assert m["waypoint_xy_error_m"] == pytest.approx(0.1)
    assert mean_rows([m, score(case, case.gt)])["mpjpe_mm"] == pytest.approx(50.0, abs=1e-3)


def test_scores_are_the_metrics_modules_on_the_aligned_motion(case):
    from pipeline.hoi.evaluate import _hand_sdf, motion_of, thresholds
    from pipeline.hoi.interpolation import interpolate
    from pipeline.metrics import contacts, hoi, motion

    moved = copy.deepcopy(case.gt)
    moved.t = moved.t * 1.1  # a longer motion: the score maps its span onto the ground truth's
    moved.keypoints = moved.keypoints + np.array([0.02, -0.01, 0.0])
    moved.obj_pos = moved.obj_pos + np.array([0.0, 0.03, 0.0])
    m = score(case, moved)
    al = interpolate(moved, motion.time_aligned(moved.t, case.gt.t))
    th = thresholds(case.setup)
    mod = hoi.hoi_metrics(motion_of(al, case.setup), th, motion_of(case.gt, case.setup, labels=True))
    conditions = {"waypoint_xy_error_m", "final_target_error_m", "root_pos_error_m", "root_rot_error_rad"}
    assert set(m) - set(mod) == conditions
    assert set(mod) - set(m) == {"mpkpe_mm"}
    assert {k: m[k] for k in mod if k in m} == {k: v for k, v in mod.items() if k in m}  # bit for bit
    # and the module is the formulas: contacts from the palm SDF against the labels, MPJPE of the bodies
    prf = contacts.contact_prf(_hand_sdf(al, case.setup.shape) < th.hand_contact_m, case.gt.contacts[:, :2] > 0.5)
    assert m["contact_f1"] == prf["f1"] and m["contact_recall"] == prf["recall"]
    body = case.setup.kin.robot_body_positions
    assert m["mpjpe_mm"] == motion.mpjpe_mm(body(al), body(case.gt))
    assert mod["mpkpe_mm"] == pytest.approx(float(np.linalg.norm([0.02, -0.01])) * 1000, rel=1e-6)
    assert m["obj_pos_error_m"] == pytest.approx(0.03, rel=1e-6)
