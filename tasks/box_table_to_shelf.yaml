# Box Table To Shelf (HumanoidMimicGen LMBoxTableToShelf = LMBoxTableToShelfStaticIndustrial):
# lift a box with handles off a lab table with both palms, turn right and put it on the
# second board of a shelf rack.
# Published: lab_table (static) at (1.22, 0), yaw 90; shelf_a12 (scale 0.8, static) at
# (0.55, -0.83), yaw 90; four invisible boards on the rack's spawn sites 0-3; lab_box_handles_v2
# (default density 10, friction 1) fixed on the table top at world (1.0787, 0.0216), yaw 180,
# no object randomization; robot at x 0.73, y U[-0.06, 0.06], yaw 0, arms raised (shoulder
# roll +-0.15, elbows -0.35); success = IsStatic(box) AND IsUpright(box, 0.95) AND box in
# contact with shelf_board_1. (The published data-gen place subtask names shelf_board_3.)
# Chosen (not published): lab table 0.6 (world x) x 1.0 m, top at 0.72 m; the rack is the
# scale-1 rack of pick_drill_from_holder (0.45 x 0.90 x 1.70 m, boards at 0.10, 0.75, 1.20,
# 1.65 m) scaled by 0.8: 0.36 x 0.72 x 1.36 m, boards (top surfaces) at 0.08, 0.60, 0.96,
# 1.32 m, open on all sides; box 0.24 x 0.28 x 0.12 m with two 8 cm side handles (0.32 m
# over the handles, between the palms), 1.0 kg, origin at its centre. The box is 0.12 m tall
# so the raised hands (which sag about 3 cm under joint PD) stay 4 cm above it.
# Differences: the boards are the rack's own geoms (board_0..3, board_1 at 0.60 m, the
# published level is not known) instead of separate invisible boards 1.5 cm below the spawn
# sites; rubber palms instead of Dex3 hands.
name: box_table_to_shelf
description: Pick up the box from the table with both hands and place it on the shelf.
prompts:
  - Place box on shelf.
  - Put the box from the table onto the second shelf board.
horizon_s: 25.0
robot:
  pos: [0.73, 0.0]
  yaw_deg: 0.0
  randomize: {y: [-0.06, 0.06]}
  joints:
    left_shoulder_roll_joint: 0.15
    right_shoulder_roll_joint: -0.15
    left_elbow_joint: -0.35
    right_elbow_joint: -0.35
fixtures:
  - name: lab_table
    placement: {pos: [1.22, 0.0, 0.0], yaw_deg: 90.0}
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: top, type: box, size: [0.5, 0.3, 0.02], pos: [0.0, 0.0, 0.70], rgba: [0.85, 0.85, 0.82, 1]}
      - {name: leg_fl, type: box, size: [0.025, 0.025, 0.35], pos: [0.46, 0.26, 0.35], rgba: [0.4, 0.4, 0.42, 1]}
      - {name: leg_fr, type: box, size: [0.025, 0.025, 0.35], pos: [0.46, -0.26, 0.35], rgba: [0.4, 0.4, 0.42, 1]}
      - {name: leg_bl, type: box, size: [0.025, 0.025, 0.35], pos: [-0.46, 0.26, 0.35], rgba: [0.4, 0.4, 0.42, 1]}
      - {name: leg_br, type: box, size: [0.025, 0.025, 0.35], pos: [-0.46, -0.26, 0.35], rgba: [0.4, 0.4, 0.42, 1]}
    sites:
      - {name: top, pos: [0.0, 0.0, 0.72]}
  - name: shelf
    placement: {pos: [0.55, -0.83, 0.0], yaw_deg: 90.0}
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: post_fl, type: box, size: [0.016, 0.016, 0.68], pos: [0.164, 0.344, 0.68], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: post_fr, type: box, size: [0.016, 0.016, 0.68], pos: [0.164, -0.344, 0.68], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: post_bl, type: box, size: [0.016, 0.016, 0.68], pos: [-0.164, 0.344, 0.68], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: post_br, type: box, size: [0.016, 0.016, 0.68], pos: [-0.164, -0.344, 0.68], rgba: [0.35, 0.4, 0.5, 1]}
      - {name: board_0, type: box, size: [0.18, 0.36, 0.008], pos: [0.0, 0.0, 0.072], rgba: [0.6, 0.6, 0.62, 1]}
      - {name: board_1, type: box, size: [0.18, 0.36, 0.008], pos: [0.0, 0.0, 0.592], rgba: [0.6, 0.6, 0.62, 1]}
      - {name: board_2, type: box, size: [0.18, 0.36, 0.008], pos: [0.0, 0.0, 0.952], rgba: [0.6, 0.6, 0.62, 1]}
      - {name: board_3, type: box, size: [0.18, 0.36, 0.008], pos: [0.0, 0.0, 1.312], rgba: [0.6, 0.6, 0.62, 1]}
    sites:
      - {name: level_0, pos: [0.0, 0.0, 0.08]}
      - {name: level_1, pos: [0.0, 0.0, 0.60]}
      - {name: level_2, pos: [0.0, 0.0, 0.96]}
      - {name: level_3, pos: [0.0, 0.0, 1.32]}
objects:
  - name: box
    # Table corner (-0.371296, 0.581634) + (0.23, -0.56): table + (-0.1413, 0.0216), i.e. world
    # (1.0787, 0.0216); bottom 0.5 mm above the top.
    placement: {relative_to: lab_table/top, pos: [-0.1413, 0.0216, 0.0605], yaw_deg: 180.0}
    mass: 1.0
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: body, type: box, size: [0.12, 0.14, 0.06], rgba: [0.3, 0.45, 0.7, 1]}
      - {name: handle_l, type: box, size: [0.04, 0.01, 0.012], pos: [0.0, 0.15, 0.015], rgba: [0.15, 0.15, 0.15, 1]}
      - {name: handle_r, type: box, size: [0.04, 0.01, 0.012], pos: [0.0, -0.15, 0.015], rgba: [0.15, 0.15, 0.15, 1]}
    sites:
      - {name: bottom, pos: [0.0, 0.0, -0.06]}
skills:
  - name: pick_box
    end_effectors: [left_palm, right_palm]
    object: box
  - name: place_box
    end_effectors: [left_palm, right_palm]
    object: shelf
    after: [pick_box]
success:
  predicate:
    all:
      - static: {body: box}
      - upright: {body: box, min_cos: 0.95}
      - contact: {a: box, b: shelf/board_1}
# Constructed states (world coordinates of the nominal layout; board_1's top at 0.60 m, the
# rack centred at (0.55, -0.83)). "On a board" puts the box bottom 1 mm into it.
examples:
  - name: on_board_1
    success: true
    objects: {box: {pos: [0.55, -0.83, 0.659], yaw_deg: 90.0}}
  - name: on_table
    success: false
  - name: on_board_2
    success: false
    objects: {box: {pos: [0.55, -0.83, 1.019], yaw_deg: 90.0}}
  - name: on_board_1_still_moving
    success: false
    objects: {box: {pos: [0.55, -0.83, 0.659], yaw_deg: 90.0, lin_vel: [0.0, 0.05, 0.0]}}
  - name: on_board_1_tilted_20_deg  # cos 20 = 0.94 < 0.95
    success: false
    objects: {box: {pos: [0.55, -0.83, 0.659], euler_deg: [20.0, 0.0, 90.0]}}
# Scripted source demonstration (pipeline/task/demo.py). Box frame (yaw 180): local +x points
# to world -x (toward the robot), local +y to world -y, so the left palm is at local -y. Shelf
# frame (yaw 90): local +x points to world +y (toward the table), local +y to world -x.
# The palms grip the box from above, like suction cups (palm adhesion pulls the box up along
# the contact normal): the 2 cm handles are too small for the 3.5 cm hand capsules, and a
# side grip slides out (MuJoCo's soft friction creeps under load). Each hand capsule is rolled
# 90 deg (its 14 deg slant then points up) and pitched 10 deg down, so it lies nearly flat on
# the top (a line contact: the box does not swing) with the wrist 2 cm higher, clear of the
# box's near edge. The vertical budget is tight: box 0.12 m + hands on top 7 cm + wrists 2 cm
# must pass under board_2 (0.944 m) at the rack yet leave the table top (0.72 m).
demo:
  steps:
    - {label: approach, walk_to: {object: box, pos: [0.35, 0.0], yaw_deg: 180.0}}
    # The raised hands are above the box already: they move over its top, 5.5 cm clear.
    - {label: pre_contact, reach: {object: box, palms: {left_palm: [0.03, -0.08, 0.15], right_palm: [0.03, 0.08, 0.15]},
                                   orient: {left_palm: [90.0, 0.0, -170.0], right_palm: [-90.0, 0.0, 170.0]}}}
    # Capsule centres 1 cm below touching the top (0.06 + 0.035): pressed on, then blocked.
    - {label: contact, reach: {object: box, palms: {left_palm: [0.03, -0.08, 0.085], right_palm: [0.03, 0.08, 0.085]},
                               orient: {left_palm: [90.0, 0.0, -170.0], right_palm: [-90.0, 0.0, 170.0]}, tolerance: 0.03}}
    - {label: grasp, grasp: {left: 1.0, right: 1.0}}
    # 3.5 cm up (tolerance 1 cm: it must really lift). Walking lowers the pelvis to 0.75 m and
    # the box settles in the grip, so it brushes the table top for the first steps; higher,
    # the wrists meet board_2 at the rack.
    - {label: lift, move: {palms: {left_palm: [0.0, 0.0, 0.035], right_palm: [0.0, 0.0, 0.035]}, tolerance: 0.01}}
    # One walk (turn right and step to the rack), as generation walks between skills: the box
    # arrives 0.36 m ahead of the pelvis, over board_1, 7.5 cm right of the rack's centre: the
    # turn sweeps it 1-2 cm past the right front post, the settling sway stays off the left
    # one. A slower turn (0.35 rad/s, not 0.5) overshoots the heading less while settling.
    - {label: carry, walk_to: {object: shelf, pos: [0.45, 0.075], yaw_deg: -180.0, max_speed: [0.3, 0.15, 0.35]}}
    # Palms (3 cm nearer than the box centre) 0.11 m behind the board's front edge: the box
    # centre ends 0.11 m in, its footprint on the board. They aim 5 mm above touching the top
    # of the box resting flat (0.755 m): the box hangs tilted in the grip (z axis cos 0.97), so
    # its low edge meets the board first and stops them 2-3.5 cm from that aim. Released, it
    # drops flat and the palms, following it to their aim, come off its top. (Aimed 2 cm below,
    # they pressed it on, stayed on its top after the release and slid over it in the retreat.)
    - {label: place, reach: {object: shelf, palms: {left_palm: [0.07, -0.08, 0.76], right_palm: [0.07, 0.08, 0.76]},
                             tolerance: 0.05}}
    - {label: release, grasp: {left: 0.0, right: 0.0}}
    # Back toward the robot and up, between the boards: the forearms clear the box's near edge.
    - {label: retreat, reach: {object: shelf, palms: {left_palm: [0.20, -0.10, 0.80], right_palm: [0.20, 0.10, 0.80]},
                               tolerance: 0.04}}
    - {label: hold, hold: 1.0}
