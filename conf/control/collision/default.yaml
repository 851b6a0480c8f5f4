# conf/control/collision: see pipeline/control/collision/config.py
# Every robot link and task body is a union of spheres fitted to its collision geoms and
# inflated by `margin`, so the model never misses a contact MuJoCo would report.
margin: 0.01
# Surfaces are subdivided to this edge length; every surface point then lies within
# spacing / sqrt(3) of a sample, so coverage_tol must be at least that (5.8 mm here).
sample_spacing: 0.01
coverage_tol: 0.006
grid_resolution: 0.01
cache_dir: assets/cache/spheres
# The soles stand on the floor.
floor_contact_bodies: ['.*_ankle_roll_link']
self_collision: true
# Body pairs MuJoCo checks but the inflated spheres cannot separate in normal poses; MuJoCo's
# own exclusions (parent-child, <exclude>) are always applied on top.
self_exclude: []
path_step: 0.05
