# Fig.106-107 at 0.1 rad/s (a variant of hovercraft_obstacle_circle, whose
# literal 0.01 rad/s of (92) never reaches the obstacle): Three hovercraft
# under the camera and radio (section 6.3): the leader with (87) (tracking
# (84), effort, obstacle (85)/(86)), the followers with (88)/(89) in a
# triangle (2 keeps to 1, 3 to 1 and 2), r_ij = 0.1 m and the obstacle (90),
# horizon (80). The thesis gives no initial states: all start at rest in
# formation just below the reference's start (4, 2.5), heading along the
# circle. The circle of (92) (centre (2.5, 2.5) m, radius 1.5 m) passes 0.1 m
# from the obstacle's centre, so the reference runs through the obstacle from
# about t = 35 s (angle 232°) and the fleet has to go round it; 50 s.
#   scripts/experiment hovercraft_obstacle_circle_fast [--lockstep]
duration_s: 50
seed: 1
obstacles: [{center: [1.5, 1.25], radius: 0.4, P: 1}]   # (90), P of (86)
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:
    - {id: 1, model: hovercraft, initial_state: [0, 0, 0, 3.9, 2.2, 1.5708], parameter_seed: 1}  # below (92)'s start (4, 2.5)
    - {id: 2, model: hovercraft, initial_state: [0, 0, 0, 3.85, 2.11, 1.5708], parameter_seed: 2}
    - {id: 3, model: hovercraft, initial_state: [0, 0, 0, 3.95, 2.11, 1.5708], parameter_seed: 3}
vision_emulator:  # camera defaults: 25 Hz, σ 2 mm / 0.01 rad, central differences, delay 20-60 ms (T_SD (41))
  address: 127.0.0.1:9102
  nodes:
    - {id: 1, address: 127.0.0.1:9110}
    - {id: 2, address: 127.0.0.1:9111}
    - {id: 3, address: 127.0.0.1:9112}
radio_bridge:  # radio defaults: 50 Hz frames, 12-bit D/A over ±10 V, 200 V/s, T_cmd 0.25 s, 5 ms latency
  address: 127.0.0.1:9103
  channels: [{id: 1, neutral_v: [0, 0]}, {id: 2, neutral_v: [0, 0]}, {id: 3, neutral_v: [0, 0]}]
fleet:
  # (80); beyond the thesis, the separation term at the default 5 cm (docs/scale.md): round
  # the obstacle two of them came within 4.6 cm (lockstep, seed 1) without it; with it the
  # closest pair keeps 5.84-7.83 cm (seeds 1-3), every edge within 1.9 cm, the clearance
  # 0.43-0.45 m. Over the plan's first 0.5 s, not the wheeled default 0.2: a hovercraft
  # brakes slowly (over 0.2 s 5.31-7.38 cm; over the whole horizon the formation ends 0.8-5.7
  # cm off and the leader 0.25 m from the obstacle).
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50,
        separation_m: 0.05, separation_horizon_s: 0.5}
  solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
  vehicles:
    - {id: 1, role: leader, reference: {type: circle, center: [2.5, 2.5], radius_m: 1.5, rate_rad_s: 0.1}}   # (87); the reference (91)/(92)
    - {id: 2, role: follower, neighbours: [{id: 1, r_ij: 0.1}]}   # (88)/(89), r_ij (90)
    - {id: 3, role: follower, neighbours: [{id: 1, r_ij: 0.1}, {id: 2, r_ij: 0.1}]}
