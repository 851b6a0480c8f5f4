"""Skill segmentation on constructed timelines with known boundaries, the DAG, overrides."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.skills.segment import SegmentParams, apply_overrides, segment_skills
from pipeline.skills.timeline import Timeline
from pipeline.task.dag import SkillGraphError, build_dag
from pipeline.task.schema import SkillSpec

P = SegmentParams(contact_dist=0.01, rest_speed=0.02, min_rest=5, min_gap=2, walk_speed=0.05)


def timeline(n: int, palms: dict[str, list[tuple[int, int, int]]]) -> Timeline:
    """Palms rest, approach (moving), touch the box between frames, leave, rest.

    ``palms[name]`` lists (approach_start, onset, release) triples at 50 Hz.
    """
    t = np.arange(n) / 50.0
    ee_pos, dist = {}, {}
    for name, phases in palms.items():
        pos = np.zeros((n, 3))
        d = np.full(n, 0.3)
        x = 0.0
        gap = 0.2
        for k in range(n):
            approaching = any(a <= k < o for a, o, r in phases)
            retreating = any(r < k <= r + 10 for a, o, r in phases)
            touching = any(o <= k <= r for _, o, r in phases)
            x += 0.01 if approaching or retreating else 0.0
            pos[k] = [x, 0.0, 0.0]
            if touching:
                gap = 0.0
            elif approaching:
                a, o = next((a, o) for a, o, r in phases if a <= k < o)
                gap = 0.02 + 0.17 * (o - k) / (o - a)  # closing in on the box
            elif retreating:
                gap = min(0.2, gap + 0.02)
            d[k] = gap
        ee_pos[name], dist[(name, "box")] = pos, d
    rot = np.tile(np.eye(3), (n, 1, 1))
    return Timeline(
        t,
        ee_pos,
        {e: rot for e in palms},
        ee_pos,
        np.zeros((n, 3)),
        rot,
        {"box": np.zeros((n, 3))},
        {"box": rot},
        dist,
        {},
    )


def test_recovers_known_boundaries_for_a_bimanual_skill():
    tl = timeline(200, {"left_palm": [(20, 60, 120)], "right_palm": [(25, 62, 118)]})
    skills = [SkillSpec(name="lift", end_effectors=["left_palm", "right_palm"], object="box")]
    (seg,) = segment_skills(tl, skills, build_dag(skills, "t"), P, "ep")
    assert (seg.contact_onset, seg.release) == (62, 118)  # both palms in contact
    assert seg.approach_start == 20  # the first palm to leave rest


def test_sequential_skills_on_one_hand():
    tl = timeline(300, {"right_palm": [(10, 40, 80), (120, 150, 200)]})
    skills = [
        SkillSpec(name="a", end_effectors=["right_palm"], object="box"),
        SkillSpec(name="b", end_effectors=["right_palm"], object="box", after=["a"]),
    ]
    a, b = segment_skills(tl, skills, build_dag(skills, "t"), P, "ep")
    assert (a.approach_start, a.contact_onset, a.release) == (10, 40, 80)
    assert (b.approach_start, b.contact_onset, b.release) == (120, 150, 200)


def test_skill_that_never_happens_names_skill_and_frames():
    tl = timeline(100, {"right_palm": [(10, 40, 60)]})
    skills = [
        SkillSpec(name="a", end_effectors=["right_palm"], object="box"),
        SkillSpec(name="b", end_effectors=["right_palm"], object="box", after=["a"]),
    ]
    with pytest.raises(SkillGraphError, match=r"skill 'b' never happens.*after frame 61"):
        segment_skills(tl, skills, build_dag(skills, "t"), P, "ep")


def test_dag_cycle_and_concurrency():
    with pytest.raises(SkillGraphError, match="precedence cycle among a, b"):
        build_dag(
            [
                SkillSpec(name="a", end_effectors=["x"], object="o", after=["b"]),
                SkillSpec(name="b", end_effectors=["x"], object="o", after=["a"]),
            ],
            "tasks/t.yaml",
        )
    dag = build_dag(
        [
            SkillSpec(name="grab_l", end_effectors=["left_palm"], object="o"),
            SkillSpec(name="grab_r", end_effectors=["right_palm"], object="o", concurrent_with=["grab_l"]),
            SkillSpec(name="place", end_effectors=["right_palm"], object="o", after=["grab_r"]),
        ],
        "t",
    )
    # Concurrency reduced to precedence: place follows both members of the group.
    assert ("grab_l", "place") in dag.edges and ("grab_r", "place") in dag.edges
    assert dag.frontier(set()) == ["grab_l", "grab_r"]
    assert dag.frontier({"grab_l", "grab_r"}) == ["place"]


def test_overrides_pin_and_shift_and_are_recorded():
    tl = timeline(200, {"right_palm": [(20, 60, 120)]})
    skills = [SkillSpec(name="a", end_effectors=["right_palm"], object="box")]
    segs = segment_skills(tl, skills, build_dag(skills, "t"), P, "ep")
    apply_overrides(segs, {"a": {"release": {"shift": 5}, "approach_start": {"frame": 15}}}, "o")
    assert (segs[0].approach_start, segs[0].release) == (15, 125)
    assert segs[0].automatic == {"approach_start": False, "contact_onset": True, "release": False}
    with pytest.raises(SkillGraphError, match="out of order"):
        apply_overrides(segs, {"a": {"contact_onset": {"frame": 190}}}, "o")
    with pytest.raises(SkillGraphError, match="unknown skill 'zzz'"):
        apply_overrides(segs, {"zzz": {"release": {"shift": 1}}}, "o")


def test_pick_then_place_splits_at_lift_off_and_places_with_the_held_object():
    """The hands never touch the shelf: placing is the held box reaching it."""
    tl = timeline(220, {"left_palm": [(20, 60, 170)], "right_palm": [(22, 61, 170)]})
    box = np.zeros((220, 3))
    box[100:, 2] = np.minimum(0.2, 0.01 * np.arange(120))  # lifted from frame 100, carried
    tl.obj_pos["box"] = box
    tl.obj_pos["shelf"] = np.zeros((220, 3))
    tl.obj_rot["shelf"] = tl.obj_rot["box"]
    for e in ("left_palm", "right_palm"):
        tl.hand_dist[(e, "shelf")] = np.full(220, 0.3)
    to_shelf = np.full(220, 0.3)
    to_shelf[150:] = 0.0  # on the shelf from frame 150; hands let go at 170
    tl.fixture_dist[("box", "shelf")] = to_shelf
    palms = ["left_palm", "right_palm"]
    skills = [SkillSpec(name="pick", end_effectors=palms, object="box"),
              SkillSpec(name="place", end_effectors=palms, object="shelf", after=["pick"])]  # fmt: skip
    pick, place = segment_skills(tl, skills, build_dag(skills, "t"), P, "t")
    assert (pick.contact_onset, pick.release) == (61, 100)  # the box leaves its support at 101
    assert (place.approach_start, place.contact_onset, place.release) == (101, 150, 170)


def test_place_that_never_reaches_its_target_is_named():
    tl = timeline(220, {"left_palm": [(20, 60, 170)]})
    box = np.zeros((220, 3))
    box[100:, 2] = 0.1
    tl.obj_pos["box"] = box
    tl.hand_dist[("left_palm", "shelf")] = np.full(220, 0.3)
    tl.fixture_dist[("box", "shelf")] = np.full(220, 0.2)
    skills = [SkillSpec(name="pick", end_effectors=["left_palm"], object="box"),
              SkillSpec(name="place", end_effectors=["left_palm"], object="shelf", after=["pick"])]  # fmt: skip
    with pytest.raises(SkillGraphError, match=r"'box' never reaches 'shelf'"):
        segment_skills(tl, skills, build_dag(skills, "t"), P, "t")
