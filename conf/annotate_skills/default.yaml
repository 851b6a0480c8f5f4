# Automatic skill segmentation of the source demo (pipeline/skills).
contact_dist: 0.0005  # simulated episodes: MuJoCo reports contact at touch; 0.5 mm absorbs replay noise
contact_dist_kinematic: 0.03
rest_speed: 0.02
min_rest: 3
walk_speed: 0.05
min_gap: 3
object_speed: 0.02
# Manual boundaries, e.g. {lift_box: {release: {shift: 3}, approach_start: {frame: 40}}}
overrides: {}
