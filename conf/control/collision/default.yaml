# conf/control/collision: see pipeline/control/collision/config.py
# Every robot link and task body is a union of spheres fitted to its collision geoms and
# inflated by `margin`, so the model never misses a contact MuJoCo would report.
margin: 0.01
# Surfaces are sampled on a lattice this fine; every surface point then lies within
# spacing / sqrt(2) of a sample on box faces (4.2 mm here), which coverage_tol must exceed.
sample_spacing: 0.006
coverage_tol: 0.0045
grid_resolution: 0.01
cache_dir: assets/cache/spheres
# The soles stand on the floor.
floor_contact_bodies: ['.*_ankle_roll_link']
self_collision: true
# Body pairs MuJoCo checks but the inflated spheres cannot separate in normal poses; MuJoCo's
# own exclusions (parent-child, <exclude>) are always applied on top.
self_exclude: []
path_step: 0.05
