# Push Button (HumanoidMimicGen LMPushButton): walk to a control panel and press its red button
# with the right palm. The panel stands on a post 0.8 m high; the button is a spring-loaded
# slide joint with 12 mm travel. Sizes are not published; these are plausible choices.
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
        pos: [0.0, 0.0, 0.81]
        mass: 0.02
        joint: {name: button_press, type: slide, axis: [0, 0, 1], range: [-0.012, 0.0], stiffness: 800.0, damping: 2.0}
        geoms:
          - {name: cap, type: cylinder, size: [0.03, 0.012], rgba: [0.85, 0.1, 0.1, 1]}
        sites:
          - {name: top, pos: [0.0, 0.0, 0.012]}
skills:
  - name: press_button
    end_effectors: [right_palm]
    object: button
success:
  predicate:
    # 80 % of the button's travel.
    joint: {name: button_press, max: -0.0096}
