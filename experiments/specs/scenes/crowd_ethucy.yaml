# A real crowd: pedestrians of the UCY "zara01" shopping street (crowds_zara01.txt, 0.4 s per row,
# research use; read from ../shared/datasets/ethucy/, not shipped with leash) replayed around the robot.
# File time 180-240 s is the busiest minute (about 8 people at once); the street's x axis is laid along
# world x and shifted so the robot and the leader walk along its lower pavement. Replayed people do
# not react to the robot (they are a recording), so collisions_people counts where a planner would
# have had to dodge.
# Without ../shared/datasets this spec does not validate (the replay file is missing).
experiment: crowd_ethucy
kind: scene
description: >-
  The leader walks along a street while real pedestrians replayed from an ETH/UCY recording pass
  (scene.people.replay.path; as shipped UCY zara01, file time 180-240 s); the robot is driven along
  behind the leader.
seeds: {start: 1, count: 3}

cases:
  replay:
    description: the recording at scene.people.replay.path (as shipped UCY zara01, its busiest minute)

scene:
  duration_s: 40
  people:
    leader_id: 1
    people:
      - {id: 1, behaviour: path, x_m: 1.5, y_m: -2.6, start_s: 1.0,
         waypoints: [{x_m: 12.0, y_m: -2.4, speed_mps: 0.8, stop_s: 5.0}, {x_m: 9.0, y_m: -2.6, speed_mps: 0.7}]}
    replay:
      enabled: true
      path: ../../../../shared/datasets/ethucy/crowds_zara01.txt
      file:
        frame_period_s: 0.4
        time_window_start_s: 180
        time_window_end_s: 240
        translation_x_m: -1.5
        translation_y_m: -5.0
      id_offset: 1000
  robot: {x_m: 0.0, y_m: -2.8, yaw_deg: 0.0}
  aoa:
    rf:
      noise: {mode: link_budget}

drive:
  type: path
  start_s: 2.0
  speed_mps: 0.6
  waypoints: [{x_m: 10.0, y_m: -2.8}]
