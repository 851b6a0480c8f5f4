# Push Shelf Forward (HumanoidMimicGen LMPushShelfForward): push a mobile shelving cart with a
# box on it about 2.5 m forward into a marked zone.
# Published: mobile_shelving_cart (dynamic, free joint, density 200) at x 1.5 +- 0.1,
# y +-0.1, yaw -180 +- 3.6; target_zone_trigger (static) at x 4.0 +- 0.1, y +-0.1,
# yaw 180 +- 9; cardbox_a1 (scale 0.7, friction (2, 1, 1), density 10) on the cart top at
# +-0.05 in x and y, yaw uniform over 360; robot at the origin; success = cart upright (0.8)
# AND planar distance cart origin - target origin <= 0.30 AND cart in contact with the box.
# Chosen (not published): cart 0.80 x 0.50 m, 10 kg, two shelves (top surface 0.76 m, lips
# 3 cm), a push handle at 0.935 m on the end facing the robot (local +x; yaw 180 turns it to
# -x), four wheels as 4 cm spheres with friction 0.05 and contact priority 1 (so the floor's
# friction 1.0 does not win the max rule): a 4.9 N push moves it; cart origin on the floor
# under its centre. Box 0.28 x 0.24 x 0.20 m, 1.0 kg (its yawed footprint fits inside the
# lips at every sampled offset). Target zone: a non-colliding 0.8 x 0.6 m green patch.
# Differences: sliding low-friction wheels instead of the cart model's (unknown) casters;
# rubber palms instead of Dex3 hands.
name: push_shelf_forward
description: Push the shelving cart with the box on it into the marked area.
prompts:
  - Push the shelf with the box to the marked area.
  - Push the cart forward to the green zone.
horizon_s: 25.0
robot:
  pos: [0.0, 0.0]
  yaw_deg: 0.0
fixtures:
  - name: target
    placement: {pos: [4.0, 0.0, 0.0], yaw_deg: 180.0}
    randomize: {x: [-0.1, 0.1], y: [-0.1, 0.1], yaw_deg: [-9.0, 9.0]}
    geoms:
      - {name: zone, type: box, size: [0.4, 0.3, 0.001], pos: [0.0, 0.0, 0.001], rgba: [0.2, 0.8, 0.3, 0.35], collide: false}
    sites:
      - {name: center, pos: [0.0, 0.0, 0.0]}
objects:
  - name: cart
    placement: {pos: [1.5, 0.0, 0.001], yaw_deg: -180.0}
    randomize: {x: [-0.1, 0.1], y: [-0.1, 0.1], yaw_deg: [-3.6, 3.6]}
    mass: 10.0
    friction: [1.0, 0.005, 0.0001]
    geoms:
      - {name: wheel_fl, type: sphere, size: [0.04], pos: [0.34, 0.21, 0.04], rgba: [0.1, 0.1, 0.1, 1], friction: [0.05, 0.005, 0.0001], priority: 1}
      - {name: wheel_fr, type: sphere, size: [0.04], pos: [0.34, -0.21, 0.04], rgba: [0.1, 0.1, 0.1, 1], friction: [0.05, 0.005, 0.0001], priority: 1}
      - {name: wheel_bl, type: sphere, size: [0.04], pos: [-0.34, 0.21, 0.04], rgba: [0.1, 0.1, 0.1, 1], friction: [0.05, 0.005, 0.0001], priority: 1}
      - {name: wheel_br, type: sphere, size: [0.04], pos: [-0.34, -0.21, 0.04], rgba: [0.1, 0.1, 0.1, 1], friction: [0.05, 0.005, 0.0001], priority: 1}
      - {name: post_fl, type: box, size: [0.015, 0.015, 0.435], pos: [0.385, 0.235, 0.515], rgba: [0.7, 0.72, 0.75, 1]}
      - {name: post_fr, type: box, size: [0.015, 0.015, 0.435], pos: [0.385, -0.235, 0.515], rgba: [0.7, 0.72, 0.75, 1]}
      - {name: post_bl, type: box, size: [0.015, 0.015, 0.35], pos: [-0.385, 0.235, 0.43], rgba: [0.7, 0.72, 0.75, 1]}
      - {name: post_br, type: box, size: [0.015, 0.015, 0.35], pos: [-0.385, -0.235, 0.43], rgba: [0.7, 0.72, 0.75, 1]}
      - {name: shelf_low, type: box, size: [0.4, 0.25, 0.01], pos: [0.0, 0.0, 0.20], rgba: [0.6, 0.62, 0.65, 1]}
      - {name: shelf_top, type: box, size: [0.4, 0.25, 0.01], pos: [0.0, 0.0, 0.75], rgba: [0.6, 0.62, 0.65, 1]}
      - {name: lip_front, type: box, size: [0.005, 0.25, 0.015], pos: [0.395, 0.0, 0.775], rgba: [0.7, 0.72, 0.75, 1]}
      - {name: lip_back, type: box, size: [0.005, 0.25, 0.015], pos: [-0.395, 0.0, 0.775], rgba: [0.7, 0.72, 0.75, 1]}
      - {name: lip_left, type: box, size: [0.4, 0.005, 0.015], pos: [0.0, 0.245, 0.775], rgba: [0.7, 0.72, 0.75, 1]}
      - {name: lip_right, type: box, size: [0.4, 0.005, 0.015], pos: [0.0, -0.245, 0.775], rgba: [0.7, 0.72, 0.75, 1]}
      - {name: handle, type: box, size: [0.015, 0.25, 0.015], pos: [0.385, 0.0, 0.935], rgba: [0.15, 0.3, 0.7, 1]}
    sites:
      - {name: top, pos: [0.0, 0.0, 0.76]}
      - {name: handle, pos: [0.385, 0.0, 0.935]}
  - name: box
    placement: {relative_to: cart/top, pos: [0.0, 0.0, 0.1005], yaw_deg: 0.0}
    randomize: {x: [-0.05, 0.05], y: [-0.05, 0.05], yaw_deg: [-180.0, 180.0]}
    mass: 1.0
    friction: [2.0, 0.005, 0.0001]
    geoms:
      - {name: body, type: box, size: [0.14, 0.12, 0.1], rgba: [0.76, 0.6, 0.42, 1]}
    sites:
      - {name: bottom, pos: [0.0, 0.0, -0.1]}
skills:
  - name: reach_handle
    end_effectors: [left_palm, right_palm]
    object: cart
  - name: push_to_target
    end_effectors: [left_palm, right_palm]
    object: target
    after: [reach_handle]
success:
  predicate:
    all:
      - upright: {body: cart, min_cos: 0.8}
      - planar_distance: {a: cart, b: target, max: 0.30}
      - contact: {a: cart, b: box}
# Constructed states (world coordinates of the nominal layout; target at (4.0, 0)).
examples:
  - name: at_target_with_box
    success: true
    objects:
      cart: {pos: [3.85, 0.1, 0.0], yaw_deg: 180.0}
      box: {relative_to: cart/top, pos: [0.0, 0.0, 0.099]}
  - name: at_start
    success: false
  - name: short_of_target  # 0.40 m away
    success: false
    objects:
      cart: {pos: [3.6, 0.0, 0.0], yaw_deg: 180.0}
      box: {relative_to: cart/top, pos: [0.0, 0.0, 0.099]}
  - name: box_fell_off
    success: false
    objects:
      cart: {pos: [3.9, 0.0, 0.0], yaw_deg: 180.0}
      box: {pos: [3.9, 0.7, 0.1]}
  - name: tipped_40_deg  # cos 40 = 0.77 < 0.8, box still touching
    success: false
    objects:
      cart: {pos: [3.9, 0.0, 0.3], euler_deg: [40.0, 0.0, 180.0]}
      box: {relative_to: cart/top, pos: [0.0, 0.0, 0.0]}
# Scripted source demonstration (pipeline/task/demo.py), poses in the cart's frame (yaw 180:
# local +x points to world -x, toward the robot; the handle bar is at local x 0.385, 0.935 m
# high, its near face at 0.40). The pelvis stands 0.83 m behind the cart origin (0.43 m behind
# the bar): the palms reach the bar 0.33 m ahead of it with the elbows bent, and the toes
# stay clear of the front wheels (local x 0.38) while the gait steps.
demo:
  steps:
    - {label: approach, walk_to: {object: cart, pos: [0.83, 0.0], yaw_deg: 180.0}}
    # Hands up in front of the chest, wide (the arms do not cross on the way in), 0.24 m ahead
    # of the pelvis (closer, the forearms jam against the torso); then 6.5 cm short of
    # touching the bar, and 1 cm past touching it (pressed on, then blocked).
    - {label: raise, reach: {object: cart, palms: {left_palm: [0.59, -0.18, 0.93], right_palm: [0.59, 0.18, 0.93]},
                             orient: {left_palm: [0.0, 0.0, 180.0], right_palm: [0.0, 0.0, 180.0]}}}
    # Fingers forward: the hand capsules' tips (10.5 cm ahead of the palm sites) touch the bar's
    # near face. Palms 0.2 m apart near the middle: a wider grip couples the cart's yaw into
    # the gait and the robot steps into a wheel.
    - {label: pre_contact, reach: {object: cart, palms: {left_palm: [0.56, -0.10, 0.935], right_palm: [0.56, 0.10, 0.935]},
                                   orient: {left_palm: [0.0, 0.0, 180.0], right_palm: [0.0, 0.0, 180.0]}, tolerance: 0.03}}
    - {label: contact, reach: {object: cart, palms: {left_palm: [0.495, -0.10, 0.935], right_palm: [0.495, 0.10, 0.935]},
                               orient: {left_palm: [0.0, 0.0, 180.0], right_palm: [0.0, 0.0, 180.0]}, tolerance: 0.03}}
    # Half adhesion (75 N a palm) keeps the palms on the bar and the cart in line; the push
    # itself is the palms' normal force (a 5 N rolling resistance).
    - {label: grasp, grasp: {left: 0.5, right: 0.5}}
    # Straight ahead 2.5 m (the nominal cart-to-target distance) in the cart's frame at the
    # step's start: no turn and no side-step while pushing (a turn couples the cart's inertia
    # into the gait); the randomized layouts leave the cart within 0.2 m of the zone centre.
    # At 0.2 m/s (not the facade's 0.3) the robot does not step into the cart (8/8 seeds
    # against 6/8).
    - {label: push, walk_to: {object: cart, pos: [-1.67, 0.0], yaw_deg: 180.0, max_speed: [0.2, 0.15, 0.5]}}
    - {label: release, grasp: {left: 0.0, right: 0.0}}
    - {label: retreat, reach: {object: cart, palms: {left_palm: [0.60, -0.10, 0.935], right_palm: [0.60, 0.10, 0.935]},
                               tolerance: 0.04}}
    - {label: hold, hold: 1.0}
