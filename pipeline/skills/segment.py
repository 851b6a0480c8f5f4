"""Automatic skill segmentation from an episode's geometry timeline.

For each declared skill (in DAG order), on its end-effectors and reference object:
contact onset is the first frame after the end-effectors' previous skill where every
end-effector is within ``contact_dist`` of the object; release is the last frame of that
contact (a gap shorter than ``min_gap`` frames does not end it); approach starts when the
end-effector last left rest relative to the pelvis (speed above ``rest_speed``: walking carries
the hands but is not an approach) before the onset, not earlier than
the end of its previous skill. The task's declared labels are never read.

A skill whose reference object the hands never touch (a place on a table or shelf, a push
into a target zone) continues the previous skill on its end-effectors with the object those
hands hold (HumanoidMimicGen's pick -> place). When the robot walks while holding it (a carry,
a push), the walk is locomotion between the two skills: the previous skill ends when the walk
starts and the transfer starts when the walk ends (at the first hand motion toward the place
after it; into a zone, where the pelvis came to rest); without a walk the previous skill ends at
its object's lift-off. The transfer's contact onset is the held object reaching the reference
object (for a reference without collision geometry, a zone: the transfer's start), and its
release is the hands letting go of the held object.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from pipeline.skills.timeline import Timeline
from pipeline.task.dag import SkillDAG, SkillGraphError
from pipeline.task.schema import SkillSpec


@dataclass
class Segment:
    name: str
    end_effectors: list[str]
    object: str
    approach_start: int
    contact_onset: int
    release: int
    end: int  # last frame of the segment (the release frame)
    automatic: dict[str, bool] = field(default_factory=lambda: dict.fromkeys(
        ("approach_start", "contact_onset", "release"), True))  # fmt: skip


PLACE_CLOSING = 0.005  # m over closing_window frames: a held object moving toward its place


@dataclass
class SegmentParams:
    contact_dist: float  # m
    rest_speed: float  # m/s
    min_rest: int  # frames of motion that count as setting off
    walk_speed: float  # m/s pelvis speed above which the robot is walking
    min_gap: int  # frames
    closing_window: int = 10  # frames over which an approach must close in on the object
    object_speed: float = 0.02  # m/s: a held object moving faster has left its support


def _contact_mask(tl: Timeline, skill: SkillSpec, p: SegmentParams) -> np.ndarray:
    masks = [tl.hand_dist[(e, skill.object)] <= p.contact_dist for e in skill.end_effectors]
    return np.logical_and.reduce(masks)


def _close_gaps(mask: np.ndarray, min_gap: int) -> np.ndarray:
    out = mask.copy()
    idx = np.flatnonzero(mask)
    for a, b in itertools.pairwise(idx):
        if 1 < b - a <= min_gap:
            out[a:b] = True
    return out


def _closing(dist: np.ndarray, window: int) -> np.ndarray:
    """Frames from which the distance to the object shrinks over the next ``window`` frames
    (net: a hand that first lifts, then closes in, counts; a retreat does not)."""
    ahead = np.concatenate([dist[window:], np.full(window, dist[-1])])
    return ahead < dist - 1e-4


def _first_move(moving: np.ndarray, min_len: int) -> int | None:
    """Index of the first frame of the first run of at least ``min_len`` moving frames
    (a twitch is not a move)."""
    run = 0
    for i, m in enumerate(moving):
        run = run + 1 if m else 0
        if run >= min_len:
            return i - min_len + 1
    return None


def _motion_start(speed: np.ndarray, i: int, lo: int, floor: float, blocked: np.ndarray | None = None) -> int:
    """Back from frame ``i`` (where a move was detected) to its first frame: through frames
    faster than ``floor``, then on while the speed keeps falling (a smooth start crosses any
    threshold a few frames late); the move starts just after that local minimum, the last
    frame of rest (standing sway ends the descent there)."""

    def can_step(j: int) -> bool:
        return j > lo and (blocked is None or not blocked[j - 1])

    while can_step(i) and speed[i - 1] > floor:
        i -= 1
    j = i
    while can_step(j) and speed[j - 1] < speed[j]:
        j -= 1
    return j + 1 if j < i else i


def _rest_start(speed: np.ndarray, i: int, hi: int, floor: float) -> int:
    """Forward from ``i`` (the last frame above a detection threshold) to the first frame of
    rest: through frames faster than ``floor``, then on while the speed keeps falling."""
    while i < hi and (speed[i + 1] > floor or speed[i + 1] < speed[i]):
        i += 1
    return i


def apply_overrides(segments: list[Segment], overrides: dict, where: str) -> None:
    """Pin (``{frame: N}``) or shift (``{shift: K}``) any boundary; records what was manual."""
    by_name = {s.name: s for s in segments}
    for name, fields in overrides.items():
        if name not in by_name:
            raise SkillGraphError(f"{where}: override for unknown skill '{name}'")
        seg = by_name[name]
        for key, change in fields.items():
            if key not in seg.automatic:
                raise SkillGraphError(f"{where}: {name}.{key}: not a boundary ({', '.join(seg.automatic)})")
            if set(change) - {"frame", "shift"} or len(change) != 1:
                raise SkillGraphError(f"{where}: {name}.{key}: give exactly one of frame / shift")
            value = change["frame"] if "frame" in change else getattr(seg, key) + change["shift"]
            setattr(seg, key, int(value))
            seg.automatic[key] = False
        seg.end = seg.release
    check_segments(segments, where)


def segment_skills(tl: Timeline, skills: list[SkillSpec], dag: SkillDAG, p: SegmentParams, where: str) -> list[Segment]:
    by_name = {s.name: s for s in skills}
    free_from = dict.fromkeys({e for s in skills for e in s.end_effectors}, 0)
    dt = np.diff(tl.t, prepend=tl.t[0] - (tl.t[1] - tl.t[0]))
    base_speed = np.linalg.norm(np.diff(tl.pelvis_pos[:, :2], axis=0, prepend=tl.pelvis_pos[:1, :2]), axis=1) / dt
    walking = base_speed >= p.walk_speed  # hands swinging while walking are not approaching
    out = []
    for name in dag.order:
        skill = by_name[name]
        start = max(free_from[e] for e in skill.end_effectors)
        mask = _close_gaps(_contact_mask(tl, skill, p), p.min_gap)
        hits = np.flatnonzero(mask[start:])
        held = _holding(out, skill)
        if not len(hits) and held is not None:
            seg = _transfer(tl, skill, held, p, walking)
            out.append(seg)
            for e in skill.end_effectors:
                free_from[e] = seg.release + 1
            continue
        if not len(hits):
            closest = min(float(tl.hand_dist[(e, skill.object)][start:].min()) for e in skill.end_effectors)
            raise SkillGraphError(
                f"{where}: skill '{name}' never happens: {'+'.join(skill.end_effectors)} never within "
                f"{p.contact_dist} m of '{skill.object}' after frame {start} (closest {closest:.3f} m)"
            )
        onset = start + int(hits[0])
        off = np.flatnonzero(~mask[onset:])
        release = onset + int(off[0]) - 1 if len(off) else len(mask) - 1
        approaches = []
        for e in skill.end_effectors:
            # Arm motion, relative to the pelvis: walking carries the hands without approaching.
            speed = np.linalg.norm(np.diff(tl.ee_body[e], axis=0, prepend=tl.ee_body[e][:1]), axis=1) / dt
            closing = _closing(tl.hand_dist[(e, skill.object)], p.closing_window)
            moving = (speed >= p.rest_speed) & closing & ~walking
            first = _first_move(moving[start : onset + 1], p.min_rest)
            # The approach starts where the hand first sets off (a sustained move) after the
            # previous skill: pauses during the approach (settling) do not restart it.
            if first is None:
                approaches.append(start)
                continue
            # Back to where the motion began: the speed crosses the threshold a few frames
            # after a smooth start.
            approaches.append(_motion_start(speed, start + first, start, 0.25 * p.rest_speed, walking))
        # A multi-hand skill starts when its first hand sets off.
        approach = min(min(approaches), onset)
        out.append(Segment(name, list(skill.end_effectors), skill.object, approach, onset, release, release))
        for e in skill.end_effectors:
            free_from[e] = release + 1
    check_segments(out, where)
    return out


def _holding(done: list[Segment], skill: SkillSpec) -> Segment | None:
    """The last segment on ``skill``'s end-effectors, if it is about another object."""
    prev = [s for s in done if set(s.end_effectors) & set(skill.end_effectors)]
    return prev[-1] if prev and prev[-1].object != skill.object else None


def _hand_speed(tl: Timeline, ee: str, dt: np.ndarray) -> np.ndarray:
    """Palm speed relative to the pelvis (m/s)."""
    return np.linalg.norm(np.diff(tl.ee_body[ee], axis=0, prepend=tl.ee_body[ee][:1]), axis=1) / dt


def _walk_span(walking: np.ndarray, lo: int, hi: int, min_len: int) -> tuple[int, int] | None:
    """First and last frame of sustained walking (runs of ``min_len`` frames) in [lo, hi]."""
    runs, run = [], 0
    for i in range(lo, hi + 1):
        run = run + 1 if walking[i] else 0
        if run == min_len:
            runs.append(i - min_len + 1)
        if run >= min_len:
            last = i
    return (runs[0], last) if runs else None


def _transfer(tl: Timeline, skill: SkillSpec, held: Segment, p: SegmentParams, walking: np.ndarray) -> Segment:
    """Split ``held`` (a pick whose hands never let go before ``skill``) into the pick and
    ``skill`` (see the module docstring); a walk in between belongs to neither."""
    obj = held.object
    if obj not in tl.obj_pos:
        raise SkillGraphError(f"skill '{skill.name}': '{obj}' is not a movable object, nothing is carried")
    dt = np.diff(tl.t, prepend=tl.t[0] - (tl.t[1] - tl.t[0]))
    speed = np.linalg.norm(np.diff(tl.obj_pos[obj], axis=0, prepend=tl.obj_pos[obj][:1]), axis=1) / dt
    moving = np.flatnonzero(speed[held.contact_onset : held.release + 1] > p.object_speed)
    if not len(moving):
        raise SkillGraphError(
            f"skill '{skill.name}': the hands never touch '{skill.object}' and '{obj}' never moves while "
            f"'{held.name}' holds it (frames {held.contact_onset}-{held.release})"
        )
    release = held.release
    dist = tl.fixture_dist.get((obj, skill.object))  # None: the reference has no geometry (a zone)
    onset = None
    if dist is not None:
        touch = np.flatnonzero(dist[held.contact_onset : release + 1] <= p.contact_dist)
        touch = touch[touch > int(moving[0])]  # after it left its support
        if not len(touch):
            closest = float(dist[held.contact_onset : release + 1].min())
            raise SkillGraphError(
                f"skill '{skill.name}': '{obj}' never reaches '{skill.object}' before the hands let go "
                f"(frames {held.contact_onset}-{release}, closest {closest:.3f} m)"
            )
        onset = held.contact_onset + int(touch[0])
    # The carrying walk: sustained walking before the object reaches its place (a whole-body
    # place moves the pelvis too, after that).
    walk = _walk_span(walking, held.contact_onset, (onset - 1) if onset is not None else release, p.min_rest)
    if walk is None:  # placed where it was picked: the pick ends at lift-off
        held.release = held.end = max(held.contact_onset, held.contact_onset + int(moving[0]) - 1)
        start = held.release + 1
    else:  # carried (or pushed) by walking: the pick ends when the walk starts, the place after it
        base = np.linalg.norm(np.diff(tl.pelvis_pos[:, :2], axis=0, prepend=tl.pelvis_pos[:1, :2]), axis=1) / dt
        # back to where the pelvis set off (the weight shift before the first step)
        first = _motion_start(base, walk[0], held.contact_onset + 1, 0.25 * p.walk_speed)
        held.release = held.end = max(held.contact_onset, first - 1)
        # where the pelvis came to rest (it decelerates below walk_speed before it stops)
        start = min(_rest_start(base, walk[1], release, 0.25 * p.walk_speed), release)
        # The place starts when a hand sets off after the walk (it may first stand and settle).
        stop = onset if onset is not None else release
        moves = []
        # Toward the place (the held object closing in by 5 mm over the window): the sway of
        # settling after the walk is not a move.
        toward = (
            np.ones(len(tl.t), bool)
            if dist is None
            else np.concatenate([dist[p.closing_window :], np.full(p.closing_window, dist[-1])]) < dist - PLACE_CLOSING
        )
        # Into a zone (no geometry) there is no place motion: what the hands do after the walk
        # is letting go, part of the release.
        for e in skill.end_effectors if dist is not None else ():
            speed = _hand_speed(tl, e, dt)
            first = _first_move((speed >= p.rest_speed)[start : stop + 1] & toward[start : stop + 1], p.min_rest)
            if first is not None:
                moves.append(_motion_start(speed, start + first, start, 0.25 * p.rest_speed))
        if moves:
            start = min(moves)
    if onset is None:
        onset = start
    return Segment(skill.name, list(skill.end_effectors), skill.object, min(start, onset), onset, release, release)


def check_segments(segments: list[Segment], where: str) -> None:
    """Segments on one end-effector must not overlap; each must be ordered in itself."""
    for s in segments:
        if not s.approach_start <= s.contact_onset <= s.release:
            raise SkillGraphError(
                f"{where}: skill '{s.name}': frames out of order (approach {s.approach_start}, "
                f"onset {s.contact_onset}, release {s.release})"
            )
    for i, a in enumerate(segments):
        for b in segments[i + 1 :]:
            shared = set(a.end_effectors) & set(b.end_effectors)
            if shared and a.approach_start <= b.end and b.approach_start <= a.end:
                raise SkillGraphError(
                    f"{where}: skills '{a.name}' (frames {a.approach_start}-{a.end}) and '{b.name}' "
                    f"(frames {b.approach_start}-{b.end}) overlap on {', '.join(sorted(shared))}"
                )
