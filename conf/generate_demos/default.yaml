# HumanoidMimicGen data generation in physics (pipeline/generate). The default profile makes
# 100 accepted box_lift demos on a laptop CPU. The accepted demos' render settings (render:)
# are conf/render's.
defaults:
  - _self_  # first: render stays the last key of the group in params.yaml
  - /render@render: default
num_demos: 100
max_trials: 300
num_workers: 1
shard: 0
num_shards: 1
motion_noise: 0.01
init_noise: {joint: 0.02, base_xy: 0.03, base_yaw_deg: 3.0}
collision_check: true
locomotion_interleaving: true
track_orientation: true
# Optional closed loop on the replayed palms (toward the source's measured palm poses,
# adapted). Off: with the current whole-body IK the open-loop replay makes the push's contact
# and the feedback's extra press tips the pushed cart into the hips (push_shelf_forward 1/5
# trials with gain 0.1, 4/5 without).
palm_feedback: {gain: 0.0, max_offset: 0.03}
# Level the held object before a release (to the tilt the source left it at; see the schema):
# drill_pnp's drill came down standing on one battery edge, 8-11 deg tilted, and tipped over
# that edge once released (docs/generate.md).
level_release: {gain: 0.2, tolerance_deg: 1.5, max_angle_deg: 20.0, check_s: 0.2, max_s: 1.6}
settle_s: 0.5
walk_timeout_s: 30.0
# The last walk before a skill stops this close to the stance (the facade's default is 5 cm,
# 5 deg): see docs/generate.md.
stance_tolerance: {position: 0.03, yaw_deg: 3.0}
keep_rejected: false
