# Drill PnP 90 (HumanoidMimicGen LMDrillPnP90; paper LMDrillPnP90Bi): pick the drill up from
# the table ahead, turn 90 degrees left and stand it on the other table.
# Published: table_origin = factory_ergo_table at (1.2 +- 0.02, +-0.02), yaw -180;
# table_target = the same model at (+-0.02, 1.2 +- 0.02), yaw -90 (to the robot's left);
# powerdrill_b01 (scale 1) on table_origin at + (U[-0.28, -0.24], +-0.05), yaw +-9; robot at
# the origin; success = IsStatic(drill) (<= 0.002 m/s, <= 0.005 rad/s) AND IsUpright(drill,
# 0.95) AND both hands > 0.10 m from the drill origin AND drill in contact with table_target.
# Table (factory_ergo_table; size not published): 0.7 x 1.2 m, top at 0.72 m, as in box_lift.
# Drill (powerdrill_b01; size and mass not published): a 1.3 kg composite rigid body, origin at
# the centre of its 4.5 x 4 x 12 cm handle; battery 11 x 8 x 6 cm
# below, motor cylinder (r 3.5 cm, 18 cm long, along +x) above, chuck in front; 25 cm tall,
# bottom 0.12 m below the origin, stands upright on its battery.
# Differences: the hands-far term measures from the drill origin at the handle centre (the
# published origin is not known), plus "no palm touches the drill" (the palm holds the drill
# on top of its motor, far from that origin, see the demo); rubber right palm instead of a
# Dex3 hand; stiff drill contacts with torsional friction.
name: drill_pnp
description: Pick up the drill from one table and stand it on the table to the left.
prompts:
  - Pick up the drill from one table and place it on the other.
  - Move the drill to the table on your left.
horizon_s: 25.0
robot:
  pos: [0.0, 0.0]
  yaw_deg: 0.0
fixtures:
  - name: table_origin
    placement: {pos: [1.2, 0.0, 0.0], yaw_deg: -180.0}
    randomize: {x: [-0.02, 0.02], y: [-0.02, 0.02]}
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: top, type: box, size: [0.35, 0.6, 0.02], pos: [0.0, 0.0, 0.70], rgba: [0.55, 0.45, 0.35, 1]}
      - {name: leg_fl, type: box, size: [0.025, 0.025, 0.34], pos: [0.31, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_fr, type: box, size: [0.025, 0.025, 0.34], pos: [0.31, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_bl, type: box, size: [0.025, 0.025, 0.34], pos: [-0.31, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_br, type: box, size: [0.025, 0.025, 0.34], pos: [-0.31, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
    sites:
      - {name: top, pos: [0.0, 0.0, 0.72]}
  - name: table_target
    placement: {pos: [0.0, 1.2, 0.0], yaw_deg: -90.0}
    randomize: {x: [-0.02, 0.02], y: [-0.02, 0.02]}
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: top, type: box, size: [0.35, 0.6, 0.02], pos: [0.0, 0.0, 0.70], rgba: [0.55, 0.45, 0.35, 1]}
      - {name: leg_fl, type: box, size: [0.025, 0.025, 0.34], pos: [0.31, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_fr, type: box, size: [0.025, 0.025, 0.34], pos: [0.31, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_bl, type: box, size: [0.025, 0.025, 0.34], pos: [-0.31, 0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
      - {name: leg_br, type: box, size: [0.025, 0.025, 0.34], pos: [-0.31, -0.56, 0.34], rgba: [0.3, 0.3, 0.3, 1]}
    sites:
      - {name: top, pos: [0.0, 0.0, 0.72]}
objects:
  - name: drill
    # table_origin + (U[-0.28, -0.24], +-0.05) in world axes (world x 0.90-0.98).
    placement: {relative_to: table_origin/top, pos: [-0.26, 0.0, 0.1205], yaw_deg: 0.0}
    randomize: {x: [-0.02, 0.02], y: [-0.05, 0.05], yaw_deg: [-9.0, 9.0]}
    mass: 1.3
    friction: [1.0, 0.005, 0.0001]
    # Stiff contacts, as in drill_lift (priority 1: used against the palm and the tables): a
    # drill hanging from one palm contact would otherwise creep over it and tilt away.
    solimp: [0.99, 0.999, 0.001, 0.5, 2.0]
    # Torsional friction (condim 4, 5 mm): without it the drill spins freely under the single
    # fingertip contact and, tilted, rolls around the motor (measured: the contact walked 6 cm
    # in 6 s of holding still; with it 1 cm).
    condim: 4
    geoms:
      - {name: handle, type: box, size: [0.0225, 0.02, 0.06], rgba: [0.15, 0.15, 0.15, 1], priority: 1}
      - {name: battery, type: box, size: [0.055, 0.04, 0.03], pos: [0.005, 0.0, -0.09], rgba: [0.1, 0.1, 0.1, 1], priority: 1}
      - {name: motor, type: cylinder, size: [0.035, 0.09], pos: [0.04, 0.0, 0.095], euler_deg: [0.0, 90.0, 0.0], rgba: [0.95, 0.55, 0.1, 1], priority: 1}
      - {name: chuck, type: cylinder, size: [0.015, 0.025], pos: [0.155, 0.0, 0.095], euler_deg: [0.0, 90.0, 0.0], rgba: [0.55, 0.55, 0.55, 1], priority: 1}
    sites:
      - {name: bottom, pos: [0.0, 0.0, -0.12]}
      - {name: tip, pos: [0.18, 0.0, 0.095]}
skills:
  - name: pick_drill
    end_effectors: [right_palm]
    object: drill
  - name: place_drill
    end_effectors: [right_palm]
    object: table_target
    after: [pick_drill]
success:
  predicate:
    all:
      - static: {body: drill}
      - upright: {body: drill, min_cos: 0.95}
      - hands_far: {body: drill, min_dist: 0.10}
      # Released: the palm holds the drill on top of the motor, 0.24 m from the origin at the
      # handle centre, so hands_far alone holds while the drill is still carried.
      - not: {grasped: {body: drill}}
      - contact: {a: drill, b: table_target}
# Constructed states (world coordinates of the nominal layout; table_target top at 0.72 m,
# its near edge at y = 0.85). "Placed" puts the drill bottom 1 mm into the top.
examples:
  - name: placed_on_target
    success: true
    objects: {drill: {pos: [0.0, 1.1, 0.839], yaw_deg: 90.0}}
  - name: on_origin_table
    success: false
  - name: placed_still_moving
    success: false
    objects: {drill: {pos: [0.0, 1.1, 0.839], yaw_deg: 90.0, lin_vel: [0.0, 0.05, 0.0]}}
  - name: placed_tilted_25_deg  # cos 25 = 0.91 < 0.95
    success: false
    objects: {drill: {pos: [0.0, 1.1, 0.839], euler_deg: [25.0, 0.0, 90.0]}}
  - name: placed_hand_still_near  # right palm 7 cm from the drill origin
    success: false
    robot: {pos: [0.0, 0.55], yaw_deg: 90.0, joints: {left_shoulder_pitch_joint: 0.1, right_shoulder_pitch_joint: 0.1, left_shoulder_roll_joint: 0.0, right_shoulder_roll_joint: 0.0, left_elbow_joint: -0.1, right_elbow_joint: -0.1}}  # forearms level
    objects: {drill: {pos: [0.156, 0.87, 0.838], yaw_deg: 90.0}}
# Scripted source demonstration (pipeline/task/demo.py). The pick is drill_lift's (poses in the
# drill's frame, see there): the fingertip adheres on top of the motor and the drill hangs
# plumb under it, which is also how it is set down upright. The place is in table_target's
# frame (yaw -90: local +x points to world -y, toward the robot's start; local +y to world +x).
demo:
  steps:
    - {label: approach, walk_to: {object: drill, pos: [-0.34, 0.14], yaw_deg: 0.0}}
    - {label: raise, reach: {object: drill, palms: {right_palm: [-0.111, -0.06, 0.311]}, orient: {right_palm: [0.0, 60.0, 0.0]}, tolerance: 0.04}}
    - {label: pre_contact, reach: {object: drill, palms: {right_palm: [-0.011, -0.02, 0.261]}, orient: {right_palm: [0.0, 60.0, 0.0]}}}
    # 1.2 cm inside the motor (drill_lift's 2.5 cm): the fingertip stopped on the top is
    # within the reach's tolerance, so the reach does not refine (each refinement aims the miss
    # deeper: the source's commanded palm went 6 cm into the motor and pressed it for 2.5 s
    # before the grasp, and replays of that press tipped the drill over in 4 of 20 trials).
    - {label: contact, reach: {object: drill, palms: {right_palm: [-0.011, -0.02, 0.211]}, orient: {right_palm: [0.0, 60.0, 0.0]}, tolerance: 0.02}}
    - {label: grasp, grasp: {right: 1.0}}
    # Up 12 cm and 8 cm back: the battery clears the table by ~7 cm, close to the body.
    - {label: lift, move: {palms: {right_palm: [-0.08, 0.0, 0.12]}}}
    # The pelvis settles from the lift before the walk: set off while still slowing, the pick's
    # end was annotated 10 frames before the walk's command (tolerance 3).
    - {label: settle, hold: 0.3}
    # World ~(-0.14, 0.70), facing +y: 0.15 m before the target table's edge (y 0.85) with the
    # drill hanging ~0.25 m ahead of the pelvis and 0.14 m to its right, over the top.
    - {label: carry, walk_to: {object: table_target, pos: [0.50, -0.14], yaw_deg: 180.0}}
    # Fingers forward (world +y) and 30 deg down as in the pick: [0, -60, 180] in this frame is
    # world Rz(90) Ry(60). Palm site over world ~(0.02, 0.965): the drill lands ~15 cm inside
    # the edge. Hanging, the palm site is 0.242 m above the drill origin, so the drill just
    # touches the top (origin at 0.84) with the palm at 1.082: 4 cm above that first, then
    # 1.7 cm below it, so the drill is pressed onto its battery (standing it up straight) while
    # the adhesion still holds. Deeper, the arm pushes the robot back and drags the drill.
    - {label: pre_place, reach: {object: table_target, palms: {right_palm: [0.235, 0.02, 1.12]}, orient: {right_palm: [0.0, -60.0, 180.0]}, tolerance: 0.03}}
    - {label: place, reach: {object: table_target, palms: {right_palm: [0.235, 0.02, 1.065]}, orient: {right_palm: [0.0, -60.0, 180.0]}, tolerance: 0.03}}
    - {label: release, grasp: {right: 0.0}}
    # The fingertip springs off the motor as the adhesion stops; 15 cm up, clear of the drill.
    - {label: retreat, move: {palms: {right_palm: [0.0, 0.0, 0.15]}}}
    - {label: hold, hold: 1.0}
