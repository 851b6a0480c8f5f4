# Push Button (HumanoidMimicGen LMPushButton): walk to a control panel and press its red button
# with the right palm.
# Published: control_box (static) at x U[1.0, 1.5], y U[0, 0.5], yaw 90; control panel
# (static) at box + (-0.3, U[-0.42, -0.38]), 0.8 m above the box origin, yaw 90; the button is
# the panel's first joint; robot at the origin; success = button joint in [-1, -0.01].
# Chosen (not published): cabinet 0.4 x 0.5 x 0.9 m; the panel on a 0.76 m post with its plate
# at 0.76-0.80 m; a mushroom button (cap 7 cm wide, its top 6.5 cm above the plate, so a palm
# reaches it before its fingers reach the plate), a slide joint in metres, 12 mm travel, spring
# 300 N/m (3.6 N at full travel), damping 2; fully pressed, the cap stays 3 mm clear of the
# plate (a static body collides with its child).
# Differences: the panel stands on its own post from the floor (origin at the floor, plate at
# 0.8 m) instead of hanging 0.8 m above the box origin; pressed = 80 % of the travel (9.6 mm)
# instead of 10 mm; rubber right palm instead of a Dex3 hand.
name: push_button
description: Press the red button on the control panel with the right hand.
prompts:
  - Press red button.
  - Push the red button on the panel.
horizon_s: 25.0
robot:
  pos: [0.0, 0.0]
  yaw_deg: 0.0
fixtures:
  - name: control_box
    # World x in [1.0, 1.5], y in [0, 0.5], yaw 90.
    placement: {pos: [1.25, 0.25, 0.0], yaw_deg: 90.0}
    randomize: {x: [-0.25, 0.25], y: [-0.25, 0.25]}
    geoms:
      - {name: cabinet, type: box, size: [0.25, 0.2, 0.45], pos: [0.0, 0.0, 0.45], rgba: [0.35, 0.4, 0.45, 1]}
    sites:
      - {name: base, pos: [0.0, 0.0, 0.0]}
  - name: panel
    # Control box + (-0.3, U[-0.42, -0.38]) in world axes, yaw 90.
    placement: {relative_to: control_box/base, pos: [-0.3, -0.4, 0.0], yaw_deg: 90.0}
    randomize: {y: [-0.02, 0.02]}
    geoms:
      - {name: post, type: box, size: [0.04, 0.04, 0.38], pos: [0.0, 0.0, 0.38], rgba: [0.25, 0.25, 0.25, 1]}
      - {name: plate, type: box, size: [0.2, 0.12, 0.02], pos: [0.0, 0.0, 0.78], rgba: [0.85, 0.8, 0.2, 1]}
    bodies:
      - name: button
        pos: [0.0, 0.0, 0.84]
        mass: 0.02
        joint: {name: button_press, type: slide, axis: [0, 0, 1], range: [-0.012, 0.0], stiffness: 300.0, damping: 2.0}
        geoms:
          - {name: cap, type: cylinder, size: [0.035, 0.025], rgba: [0.85, 0.1, 0.1, 1]}
        sites:
          - {name: top, pos: [0.0, 0.0, 0.025]}
skills:
  - name: press_button
    end_effectors: [right_palm]
    object: button
success:
  predicate:
    # 80 % of the button's travel.
    joint: {name: button_press, max: -0.0096}
# Constructed states (nominal layout).
examples:
  - name: pressed_fully
    success: true
    joints: {button_press: -0.011}
  - name: at_rest
    success: false
  - name: pressed_40_percent
    success: false
    joints: {button_press: -0.005}
# Scripted source demonstration (pipeline/task/demo.py), poses in the panel's / button's frame
# (yaw 90: local +y points to world -x, toward the robot's start).
demo:
  steps:
    - {label: approach, walk_to: {object: panel, pos: [0.15, 0.42], yaw_deg: -90.0}}
    # The hand rises in front of the panel first, then moves over the button (not past it).
    - {label: raise, reach: {object: button, palms: {right_palm: [0.05, 0.25, 0.10]}}}
    - {label: pre_contact, reach: {object: button, palms: {right_palm: [0.0, 0.0, 0.12]}}}
    # The palm aims 4.8 cm below where the fully pressed cap stops it: pressed, then blocked.
    - {label: contact, reach: {object: button, palms: {right_palm: [0.0, 0.0, 0.0]}, tolerance: 0.07}}
    - {label: press, hold: 0.3}
    - {label: release, move: {palms: {right_palm: [0.0, 0.0, 0.10]}}}
