# Automatic skill segmentation of the source demo (pipeline/skills).
contact_dist: 0.0005  # simulated episodes: MuJoCo reports contact at touch; 0.5 mm absorbs replay noise
contact_dist_kinematic: 0.03
rest_speed: 0.02
min_rest: 3
# m/s pelvis speed from which the robot counts as walking: a whole-body place after a carry
# moves the pelvis at 4-7 cm/s with both feet down (box_table_to_shelf), steps peak above 0.1
walk_speed: 0.08
min_gap: 3
object_speed: 0.02
# Manual boundaries, e.g. {lift_box: {release: {shift: 3}, approach_start: {frame: 40}}}
overrides: {}
