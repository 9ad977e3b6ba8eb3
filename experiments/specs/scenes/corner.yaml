# A corner: the leader walks past a 2 m x 2 m block (a kiosk, a building corner), 1 m from its side with the
# beacon in the right hand on the block's side, and turns around its far corner, so that for a while the
# straight line from a following robot to the leader cuts through the block. A follower that only heads
# for the leader (the related work's beacon follower) walks into it; one that avoids obstacles goes round.
# (Walking closer, 0.35 m from the block, the beacon-only tracker's LiDAR corridor along the bearing of the
# beacon held on the block's side takes the block's face for the leader, and the follower stops short.)
# The robot is moved here by a scripted drive around the block (a test driver, for recordings and the
# simulator's speed); the follow experiments use the scene with a pipeline.
experiment: corner
kind: scene
description: >-
  The leader walks along a 2 m x 2 m block and around its far corner; the line of sight from behind cuts
  the block.
seeds: {start: 1, count: 3}

cases:
  around:
    description: the leader turns right around the block's far corner and walks back along its other side

scene:
  duration_s: 40
  geometry:
    ground: true
    boxes:
      - {id: 301, semantic_class: obstacle, x_m: 5.0, y_m: -1.6, size_x_m: 2.0, size_y_m: 2.0, size_z_m: 2.0}
  people:
    leader_id: 1
    people:
      - {id: 1, behaviour: path, x_m: 2.0, y_m: 0.4, start_s: 2.0,
         waypoints: [{x_m: 7.0, y_m: 0.4, speed_mps: 0.9}, {x_m: 7.1, y_m: -3.6, speed_mps: 0.8},
                     {x_m: 3.0, y_m: -3.6, speed_mps: 0.9, stop_s: 10.0}]}
  beacon: {height_m: 1.0, offset_forward_m: 0.0, offset_left_m: -0.3}
  robot: {x_m: 0.0, y_m: 0.0, yaw_deg: 0.0}
  aoa:
    rate_hz: 5
    rf:
      noise: {mode: link_budget}

drive:
  type: path
  start_s: 3.0
  speed_mps: 0.6
  waypoints: [{x_m: 6.3, y_m: 0.6}, {x_m: 7.6, y_m: -0.3}, {x_m: 7.6, y_m: -3.0}, {x_m: 4.5, y_m: -3.9}]
