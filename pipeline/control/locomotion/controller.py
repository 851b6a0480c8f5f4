"""The lower-body controller behind the locomotion command ``(vx, vy, yaw_rate, pelvis_height)``.

Called at the control rate with the command and the 17 upper-body joint targets, it returns
torques for all 29 G1 motors: the legs walk or stand, the upper body follows its targets, all
from one inverse-dynamics QP on the state measured from MuJoCo (``wbc.WholeBodySolver``).
Standing holds the feet, keeps the CoM over their midpoint and tracks the pelvis height (a
squat). A non-zero command plans a walk (``gait.GaitPlanner``); a zero command plans a stop,
after which the robot stands again. In single support the measured DCM is compared with the
planned one and the next footsteps move with the error (push recovery).
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field

import numpy as np

from pipeline.control.locomotion.config import LocomotionConfig
from pipeline.control.locomotion.fall import FallDetector
from pipeline.control.locomotion.gait import SIDES, GaitPlanner, GaitSample
from pipeline.control.locomotion.state import StateSync
from pipeline.control.locomotion.wbc import WholeBodySolver, sole_corner_frames
from pipeline.control.placo_model import load_placo_robot
from pipeline.robot.action import UPPER_BODY_JOINTS
from pipeline.robot.config import RobotConfig
from pipeline.sim.scene import Scene

STANDING, WALKING, FALLEN = "standing", "walking", "fallen"


@dataclass
class LocomotionStatus:
    """What the controller is doing, and whether the robot fell (and why)."""

    mode: str = STANDING
    time: float = 0.0  # controller time (s since reset)
    fell: bool = False
    fall_reason: str | None = None
    fell_at: float | None = None
    solve_failures: int = 0
    replans: int = 0
    push_adaptations: int = 0
    timing_s: dict[str, float] = field(default_factory=lambda: {"sync": 0.0, "plan": 0.0, "solve": 0.0})

    @property
    def walking(self) -> bool:
        return self.mode == WALKING


def _yaw(T: np.ndarray) -> float:
    return float(np.arctan2(T[1, 0], T[0, 0]))


def _flat(T: np.ndarray) -> np.ndarray:
    """The pose on the floor: z = 0, yaw only."""
    yaw = _yaw(T)
    out = np.eye(4)
    out[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
    out[:2, 3] = T[:2, 3]
    return out


class LocomotionController:
    """Standing, walking and squatting of the G1 in physics, closed loop.

    Args:
        scene: the compiled scene (robot index, motor effort limits).
        cfg: ``cfg.control.locomotion``.
        robot_cfg: ``cfg.robot`` (MJCF for placo, home pose for the posture task).
        control_hz: rate ``step`` is called at; defaults to ``scene.sim_cfg.control_hz``.
    """

    def __init__(self, scene: Scene, cfg: LocomotionConfig, robot_cfg: RobotConfig, control_hz=None):
        self.scene, self.cfg = scene, cfg
        self.dt = 1.0 / (control_hz or scene.sim_cfg.control_hz)
        # The QP and the gait run at ``cfg.solve_hz`` (at most the call rate); between solves
        # ``step`` returns the last torques (zero-order hold), so callers keep their rate.
        self.every = max(1, round(1.0 / (self.dt * cfg.solve_hz))) if cfg.solve_hz else 1
        r = scene.robot
        self.robot = load_placo_robot(robot_cfg, frames=sole_corner_frames(cfg.solver.contact))
        self.sync = StateSync(r, self.robot)
        ctrl = scene.model.actuator_ctrlrange[r.motor_ids]
        self.lo, self.hi = ctrl[:, 0], ctrl[:, 1]
        effort = dict(zip(r.joint_names, np.minimum(-self.lo, self.hi), strict=True))
        posture = {n: robot_cfg.home.get(n, 0.0) for n in r.joint_names if n not in UPPER_BODY_JOINTS}
        s = cfg.solver
        self.wbc = WholeBodySolver(self.robot, s, self.dt * self.every, effort, UPPER_BODY_JOINTS, posture)
        self.gait = GaitPlanner(self.robot, cfg.gait, s.contact.length, s.contact.width)
        self.falls = FallDetector(scene, cfg.fall)
        self.status = LocomotionStatus()
        self._tau = np.zeros(len(r.joint_names))
        self._tick, self._t, self._height, self._height_bias = 0, 0.0, 0.0, 0.0
        self._vel = np.zeros(3)
        self._upper = np.zeros(len(UPPER_BODY_JOINTS))
        self._stand: GaitSample | None = None
        self._com, self._com_vel = np.zeros(3), np.zeros(3)
        # push recovery: the single support being corrected, the reference DCM frozen when it
        # began, the footstep offset (stance frame) applied in it and the one waiting for a
        # replan; the sum of all offsets (world: the walk's shift off its line) and the support
        # that last walked some of it back
        self._phase, self._reference, self._compensated = None, None, np.zeros(2)
        self._pending, self._drift, self._returned = np.zeros(2), np.zeros(2), None
        # side -> (measured - planned (xy, yaw) while on the floor, swing window once lifted)
        self._swing: dict[str, tuple] = {}
        # side -> whether this stance holds the foot where it landed (decided at touchdown)
        self._held: dict[str, bool] = {}
        import placo

        self._left = placo.HumanoidRobot_Side.left

    # ---------------------------------------------------------------- public API
    def reset(self, env) -> None:
        """Start standing where the robot is (call after ``env.reset``)."""
        self.sync.pull(env.data)
        self.status = LocomotionStatus()
        self.gait.trajectory = None
        self.gait.replans = 0
        self._tick, self._t = 0, 0.0
        self._stand_here()
        self._height = float(self.robot.get_T_world_frame("pelvis")[2, 3])
        self._height_bias = 0.0
        self._tau[:] = 0.0
        self._vel = np.zeros(3)
        self._upper = np.array([self.robot.get_joint(n) for n in UPPER_BODY_JOINTS])
        self._phase, self._reference, self._compensated = None, None, np.zeros(2)
        self._pending, self._drift, self._returned = np.zeros(2), np.zeros(2), None
        self._swing, self._held = {}, {}

    def step(self, env, command: np.ndarray, upper_body_targets: np.ndarray) -> np.ndarray:
        """Torques for ``scene.robot.motor_ids`` for the next control period.

        Args:
            env: the ``SimEnv`` (its measured state is read, nothing is written).
            command: ``(vx, vy, yaw_rate, pelvis_height)`` in the heading frame (SI units).
            upper_body_targets: 17 joint angles in ``UPPER_BODY_JOINTS`` order.
        """
        st = self.status
        if self._tick % self.every:
            self._tick += 1
            st.time = self._t = self._t + self.dt
            return self._tau.copy()  # hold the last solve's torques
        t0 = time.perf_counter()
        self.sync.pull(env.data)
        t1 = time.perf_counter()
        if (self._tick // self.every) % self.cfg.fall.check_every == 0 and st.mode != FALLEN:
            reason = self.falls.check(env.data)
            if reason is not None:
                st.mode, st.fell, st.fall_reason, st.fell_at = FALLEN, True, reason, self._t
        self._tick += 1
        if st.mode == FALLEN:
            st.time = self._t = self._t + self.dt
            return np.zeros_like(self._tau)  # limp: nothing sensible is left to track

        self._track_height(float(command[3]))
        step, wanted = self._step_of(command)
        if st.mode == STANDING and wanted:
            self._start_walk(step)
        if st.mode == WALKING:
            r = self.robot
            self._com = r.com_world()
            self._com_vel = np.asarray(r.com_jacobian()) @ np.asarray(r.state.qd)
            self._walk(step, wanted)
        t2 = time.perf_counter()
        if st.mode == WALKING:
            self._apply(self._feet_from_contact(self.gait.sample(self._t)))
        else:
            self._apply(self._stand)
        self.wbc.set_upper_body(self._slew_upper_body(upper_body_targets))
        tau, ok = self.wbc.solve()
        if ok:
            self._tau = np.clip(self.sync.torques(tau), self.lo, self.hi)
        else:
            st.solve_failures += 1  # keep the last torques for one tick rather than garbage
        t3 = time.perf_counter()
        st.timing_s["sync"] += t1 - t0
        st.timing_s["plan"] += t2 - t1
        st.timing_s["solve"] += t3 - t2
        st.replans = self.gait.replans
        st.time = self._t = self._t + self.dt
        return self._tau.copy()

    # ---------------------------------------------------------------- internals
    def _slew_upper_body(self, targets) -> np.ndarray:
        """The upper-body targets the QP tracks: the caller's, at most ``stand.upper_body_rate``
        rad/s away from the last ones. A policy's absolute targets may jump; tracked as a step
        (kp 200), the waist swings the trunk fast enough to throw the CoM off the feet."""
        rate = self.cfg.stand.upper_body_rate * self.dt * self.every
        self._upper = self._upper + np.clip(np.asarray(targets, float) - self._upper, -rate, rate)
        return self._upper

    def _track_height(self, wanted: float) -> None:
        lo, hi = self.cfg.stand.pelvis_height_range
        target = float(np.clip(wanted, lo, hi))
        rate = self.cfg.stand.pelvis_height_rate * self.dt * self.every
        self._height += float(np.clip(target - self._height, -rate, rate))
        # Integral action on the measured height while standing still at the target: the QP
        # alone leaves the pelvis 1-2.5 cm above it (more in a squat), so the whole-body IK's
        # postures, which assume the commanded height, would not be reached. Frozen while the
        # target slews (no wind-up from the tracking lag) and while walking.
        st = self.cfg.stand
        if self.status.mode == STANDING and self._height == target:
            error = target - float(self.robot.get_T_world_frame("pelvis")[2, 3])
            bias = self._height_bias + st.pelvis_height_ki * error * self.dt * self.every
            self._height_bias = float(np.clip(bias, -st.pelvis_height_bias_max, st.pelvis_height_bias_max))

    def _step_of(self, command) -> tuple[np.ndarray, bool]:
        """Per-step displacement for a velocity command, and whether to walk at all."""
        g = self.cfg.gait
        # Slew-limit the velocity: starts and stops ramp instead of jumping a whole step
        # length (symmetric ramps also cancel in the distance walked).
        cmd = np.asarray(command[:3], dtype=float)
        limit = np.asarray(g.max_accel) * self.dt * self.every
        self._vel += np.clip(cmd - self._vel, -limit, limit)
        vel = self._vel
        deadband = np.asarray(g.command_deadband)
        wanted = bool(np.any(np.abs(vel) > deadband) or np.any(np.abs(cmd) > deadband))
        wanted &= self._height >= self.cfg.stand.walk_pelvis_height_min
        period = self.gait.step_period
        step = np.array(
            [
                np.clip(vel[0] * period, -g.max_step_backward, g.max_step_forward),
                np.clip(vel[1] * period, -g.max_step_lateral, g.max_step_lateral),
                np.clip(vel[2] * period, -g.max_step_yaw, g.max_step_yaw),
            ]
        )
        return step, wanted

    def _start_walk(self, step: np.ndarray) -> None:
        r = self.robot
        feet = {s: _flat(r.get_T_world_frame(f"{s}_foot")) for s in SIDES}
        try:
            self.gait.start(self._t, feet["left"], feet["right"], r.com_world(), step)
        except RuntimeError:
            return  # no plan from here: keep standing, try again next tick
        self.status.mode = WALKING

    def _walk(self, step: np.ndarray, wanted: bool) -> None:
        gait, t = self.gait, self._t
        gait.command(step, stop=not wanted)
        offset = self._push_offset(t)
        returning = offset is None
        if returning:
            offset = self._line_return(t)
        # after a push the walk is replanned from the measured CoM state, not the planned one
        com_state = None if returning else (self._com, self._com_vel)
        if gait.update(t, offset, com_state):
            if offset is not None:
                self._drift = self._drift + offset
            if returning and offset is not None:
                # the plan moved on purpose: the rest of this support is measured against it
                self._reference, self._returned = gait.dcm_reference(t), self._phase
            elif offset is not None:
                # only a correction that was planned counts as applied (replans are rate-limited)
                self._compensated = self._pending
                self.status.push_adaptations += 1
        else:
            gait.extend_com_plan(t)
        if gait.finished(t):
            if self.cfg.gait.stance_feet_measured:
                # the feet stand where they landed: held at the plan's last footsteps (1-3 cm
                # and a few degrees off after a walk), the standing QP dragged them there and a
                # reach that followed twisted the robot on its soles
                self._stand_here()
            else:
                end = gait.sample(gait.trajectory.t_end)
                self._stand = self._stand_sample({s: _flat(end.feet[s]) for s in SIDES})
            gait.trajectory = None
            gait.com_plan = None
            self.status.mode = STANDING

    def _push_offset(self, t: float):
        """Landing-footstep offset (world xy) that captures the measured DCM, or ``None`` when none is needed.

        The DCM ``xi = c + c'/w`` obeys ``xi' = w (xi - zmp)``: with the planned ZMP its error to
        the planned DCM grows as ``e_T = (xi - xi_ref) e^(w tau)`` until touchdown (``tau`` the time
        left in this single support). Moving the landing footstep (and the walk after it) by
        ``e_T`` puts the measured DCM where the shifted plan expects it relative to the new
        support. ``xi_ref`` is frozen when this single support begins (replans move with the
        footsteps and would be chased; repeated corrections only add what is new), and it is
        the walk on the corrected footsteps: the placo plan from before the first correction,
        moved by the corrections since (``GaitPlanner.anchor``). placo's own replans start from
        its unpushed CoM and join the corrected footsteps only over several steps; measured
        against them, a correction still being joined was counted again at the next step.
        """
        pr, gait = self.cfg.push_recovery, self.gait
        traj = gait.trajectory
        if not pr.enabled or gait.stopping or traj.support_is_both(t):
            return None
        w = gait.omega
        t_end = float(traj.get_part_t_end(t))
        tau = max(0.0, t_end - t)
        stance = "left" if traj.support_side(t) == self._left else "right"
        # a replan restarts the trajectory's parts at the replan time: the support is known
        # by its side and its end instead
        phase = (stance, round(t_end, 3))
        if phase != self._phase:
            self._phase, self._reference, self._compensated = phase, gait.anchored_dcm(t), np.zeros(2)
        error = self._com[:2] + self._com_vel[:2] / w - self._reference(t)
        if tau < pr.min_time_left or (not np.any(self._compensated) and np.linalg.norm(error) < pr.deadband):
            return None
        T_stance = traj.get_T_world_left(t) if stance == "left" else traj.get_T_world_right(t)
        T_land = traj.get_T_world_right(t_end) if stance == "left" else traj.get_T_world_left(t_end)
        yaw = _yaw(T_stance)
        c, s = np.cos(yaw), np.sin(yaw)
        R = np.array([[c, s], [-s, c]])  # world -> stance frame
        # bound the total offset of this support in the stance foot's frame (forward, lateral)
        bound = np.asarray(pr.max_offset)
        total = np.clip(pr.gain * (R @ error) * np.exp(w * tau), -bound, bound)
        # the landing foot stays on its own side of the stance foot (no crossing), within reach;
        # ``land`` is where it was before this support's corrections
        land = R @ (np.asarray(T_land)[:2, 3] - np.asarray(T_stance)[:2, 3]) - self._compensated
        side = 1.0 if stance == "right" else -1.0  # the landing foot is +y of a right stance
        lateral = float(np.clip(side * (land[1] + total[1]), pr.min_feet_width, pr.max_feet_width))
        total[1] = side * lateral - land[1]
        local = total - self._compensated
        if np.linalg.norm(local) < pr.step_deadband:
            return None
        self._pending = total
        return R.T @ local

    def _line_return(self, t: float):
        """Footstep offset (world xy) that walks a part of the push corrections back, at most
        once per single support, in one without a push correction and with the CoM plan back
        on the walk it returns to: the corrections shift the whole walk, and without this it
        continues on the shifted line."""
        pr, gait = self.cfg.push_recovery, self.gait
        traj = gait.trajectory
        if (
            not pr.enabled
            or gait.stopping
            or self._phase is None
            or self._returned == self._phase
            or np.any(self._compensated)
            or traj.support_is_both(t)
            or float(traj.get_part_t_end(t)) - t < pr.min_time_left
            or not gait.settled(t)
            or np.linalg.norm(self._drift) < pr.step_deadband
        ):
            return None
        stance = self._phase[0]
        T_stance = traj.get_T_world_left(t) if stance == "left" else traj.get_T_world_right(t)
        yaw = _yaw(T_stance)
        c, s = np.cos(yaw), np.sin(yaw)
        R = np.array([[c, s], [-s, c]])  # world -> stance frame
        local = np.clip(-pr.return_gain * (R @ self._drift), -np.asarray(pr.return_step), np.asarray(pr.return_step))
        return R.T @ local

    def _feet_from_contact(self, ref: GaitSample) -> GaitSample:
        """Foot targets that do not fight the floor (``gait.stance_feet_measured``).

        A foot that landed off its footstep (after a push the two differ by 1-3 cm and a few
        degrees; ``gait.stance_feet_measured_from``) is where it landed, not where the plan put
        it: its target is its measured position and yaw,
        at rest, so the QP asks it for no acceleration it could only get by sliding or
        twisting the sole. When it lifts off, that offset fades out over the swing (smoothstep)
        and it lands on its planned footstep; without this the swing started with a jump of
        the offset times kp, and the reaction loaded the stance sole to its edge. A foot that
        landed on its footstep stays on the plan: held where it is, the small slips of an
        ordinary walk added up (the last walk to a table overshot by 8 cm, not 5).
        """
        if not self.cfg.gait.stance_feet_measured:
            return ref
        feet, vel = dict(ref.feet), dict(ref.feet_vel)
        traj, t = self.gait.trajectory, self._t
        for side in SIDES:
            plan = ref.feet[side]
            if ref.support[side]:
                T = self.robot.get_T_world_frame(f"{side}_foot")
                dyaw = float((_yaw(T) - _yaw(plan) + np.pi) % (2 * np.pi) - np.pi)
                dxy, keep, rate = T[:2, 3] - plan[:2, 3], 1.0, 0.0
                if side not in self._held:  # decided once per stance, at touchdown
                    lim_xy, lim_yaw = self.cfg.gait.stance_feet_measured_from
                    self._held[side] = bool(np.hypot(*dxy) > lim_xy or abs(dyaw) > np.radians(lim_yaw))
                if not self._held[side]:  # landed on its footstep: the plan holds it there
                    self._swing[side] = (None, None)
                    continue
                self._swing[side] = ((dxy, dyaw), None)
            else:
                self._held.pop(side, None)
                offset, window = self._swing.get(side, (None, None))
                if offset is None:
                    continue
                if window is None:  # lift-off: the offset fades out until touchdown
                    window = (t, max(float(traj.get_part_t_end(t)), t + 1e-3))
                    self._swing[side] = (offset, window)
                (dxy, dyaw), span = offset, window[1] - window[0]
                u = float(np.clip((t - window[0]) / span, 0.0, 1.0))
                keep, rate = 1.0 - u * u * (3.0 - 2.0 * u), -6.0 * u * (1.0 - u) / span
            c, sn = np.cos(keep * dyaw), np.sin(keep * dyaw)
            T = np.array(plan, dtype=float)
            T[:3, :3] = np.array([[c, -sn, 0.0], [sn, c, 0.0], [0.0, 0.0, 1.0]]) @ T[:3, :3]
            T[:2, 3] += keep * dxy
            feet[side] = T
            v = np.array(vel[side], dtype=float)
            v[:2] += rate * dxy
            vel[side] = v
        return dataclasses.replace(ref, feet=feet, feet_vel=vel)

    def _stand_here(self) -> None:
        feet = {s: _flat(self.robot.get_T_world_frame(f"{s}_foot")) for s in SIDES}
        self._stand = self._stand_sample(feet)

    def _stand_sample(self, feet: dict[str, np.ndarray]) -> GaitSample:
        mid = 0.5 * (feet["left"][:3, 3] + feet["right"][:3, 3])
        yl, yr = _yaw(feet["left"]), _yaw(feet["right"])
        yaw = float(np.arctan2(np.sin(yl) + np.sin(yr), np.cos(yl) + np.cos(yr)))
        zero = np.zeros(3)
        return GaitSample(
            feet=feet,
            feet_vel={s: zero for s in SIDES},
            support={s: True for s in SIDES},
            com=mid,
            com_vel=zero,
            com_acc=zero,
            dcm=mid[:2],
            yaw=yaw,
        )

    def _apply(self, ref: GaitSample) -> None:
        self.wbc.set_feet(ref.feet, ref.feet_vel, ref.support)
        self.wbc.set_com(ref.com, ref.com_vel, ref.com_acc * self.cfg.solver.com_feedforward)
        pitch = self.cfg.stand.hip_hinge.pitch(self._height)
        self.wbc.set_pelvis(ref.yaw, self._height + self._height_bias, pitch)
