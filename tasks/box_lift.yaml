# Box Lift (HumanoidMimicGen LMBoxLift): walk to a table 2 m ahead and lift a box off it with
# both palms. Sizes and masses are not published; the values below are plausible choices.
# Differences from the published task: rubber hands with palm adhesion instead of Dex3 hands;
# the box origin is its centre, so "bottom 10 cm above the table top" is origin >= 0.20 m.
name: box_lift
description: Lift the box from the table with both hands.
prompts:
  - Lift the box from the table.
  - Pick up the box on the table with both hands.
horizon_s: 25.0
robot:
  pos: [0.0, 0.0]
  yaw_deg: 0.0
fixtures:
  - name: table
    placement: {pos: [2.0, 0.0, 0.0], yaw_deg: 180.0}
    randomize: {x: [-0.02, 0.02], y: [-0.02, 0.02], yaw_deg: [-3.6, 3.6]}
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: top, type: box, size: [0.3, 0.6, 0.02], pos: [0.0, 0.0, 0.70], rgba: [0.55, 0.45, 0.35, 1]}
      - {name: leg_fl, type: box, size: [0.025, 0.025, 0.34], pos: [0.26, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_fr, type: box, size: [0.025, 0.025, 0.34], pos: [0.26, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_bl, type: box, size: [0.025, 0.025, 0.34], pos: [-0.26, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_br, type: box, size: [0.025, 0.025, 0.34], pos: [-0.26, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
    sites:
      - {name: top, pos: [0.0, 0.0, 0.72]}
objects:
  - name: box
    # On the table's near edge: table + (U[-0.26, -0.24], +-0.02) in world axes, yaw 90 +- 1.8.
    placement: {relative_to: table/top, pos: [-0.25, 0.0, 0.1005], yaw_deg: 90.0}
    randomize: {x: [-0.01, 0.01], y: [-0.02, 0.02], yaw_deg: [-1.8, 1.8]}
    mass: 1.5
    friction: [2.0, 0.005, 0.0001]
    geoms:
      - {name: body, type: box, size: [0.15, 0.125, 0.1], rgba: [0.76, 0.6, 0.42, 1]}
    sites:
      - {name: bottom, pos: [0.0, 0.0, -0.1]}
skills:
  - name: lift_box
    end_effectors: [left_palm, right_palm]
    object: box
success:
  predicate:
    all:
      - not: {contact: {a: box, b: table}}
      - height: {body: box, above: table/top, min: 0.20}
      - near_hand: {body: box, max_dist: 0.4}
