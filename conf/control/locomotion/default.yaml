# conf/control/locomotion: see pipeline/control/locomotion/config.py
# Lower-body controller: placo WalkPatternGenerator gait + DynamicsSolver torques on the state
# measured from MuJoCo. The gait and task values are the ones DESIGN.md measured to walk.
solve_hz: 125  # QP + gait rate (<= the call rate); torques are held in between
gait:
  single_support_s: 0.32  # 0.40 fell 5/20 at 0.4 m/s (commanded up to 0.48); 0.32 s: 20/20
  double_support_ratio: 0.2
  startend_double_support_ratio: 1.0
  single_support_timesteps: 8
  com_height: 0.66
  foot_height: 0.06
  foot_rise_ratio: 0.2
  feet_spacing: 0.24
  zmp_margin: 0.02
  planned_steps: 8
  stop_steps: 2
  replan_period_s: 0.1
  max_step_forward: 0.26
  max_step_backward: 0.12
  max_step_lateral: 0.10
  max_step_yaw: 0.35
  command_deadband: [0.01, 0.01, 0.02]
  max_accel: [0.5, 0.3, 1.0]
  step_tolerance: 0.01
  com_supports: 4  # two steps: the CoM replanned from the measured state joins placo's plan there
  com_end_weight: 1000.0
  com_join_tolerance: 0.01
  com_feedforward_max_speed: 0.3  # lateral CoM acceleration feed-forward below it (see gait.py)
  stance_feet_measured: true  # a stance foot's target is where it is; its offset fades out in the swing
  stance_feet_measured_from: [0.01, 2.0]  # m, deg: only a foot that landed this far off its footstep
solver:
  feet: {kp: 300.0, weight: 10.0}
  # hybrid: planar contact in double support, four corner point contacts (friction pyramids,
  # so the yaw moment is bounded) on the stance sole in single support; see wbc.py
  contact: {model: hybrid, length: 0.17, width: 0.07, mu: 0.8, weight_moments: 1.0e-3, weight_forces: 1.0e-5}
  com: {kp: 100.0, weight: 1.0}
  pelvis_orientation: {kp: 300.0, weight: 1.0}
  pelvis_height: {kp: 100.0, weight: 1.0}
  upper_body: {kp: 200.0, weight: 1.0}
  posture: {kp: 100.0, weight: 1.0e-3}
  com_feedforward: 1.0  # without it the DCM lags the plan by ~2.5 cm in every single support
  torque_limits: true
  joint_limits: false
stand:
  pelvis_height_range: [0.40, 0.78]
  pelvis_height_rate: 0.15
  walk_pelvis_height_min: 0.66
  pelvis_height_ki: 3.0  # the QP alone stands 1-2.5 cm above the commanded height
  pelvis_height_bias_max: 0.05
  hip_hinge: {height: 0.70, pitch_per_m: 2.0, max_pitch: 0.6}
  upper_body_rate: 1.5
push_recovery:
  enabled: true
  gain: 1.0
  deadband: 0.04
  step_deadband: 0.02
  max_offset: [0.12, 0.20]  # lateral 0.10: a side push toward the stance foot was not captured
  min_feet_width: 0.16
  max_feet_width: 0.45
  min_time_left: 0.05
  return_gain: 0.5  # the push shifts walked back per step; without it push_walk drifted 9 cm/m
  return_step: [0.04, 0.04]
fall:
  min_pelvis_height: 0.3
  foot_bodies: [left_ankle_roll_link, right_ankle_roll_link]
  check_every: 5
