physics_hz: 500
control_hz: 250
state_hz: 50
dataset_hz: 25
integrator: implicitfast
floor_friction: [1.0, 0.005, 0.0001]
render_samples: 0
