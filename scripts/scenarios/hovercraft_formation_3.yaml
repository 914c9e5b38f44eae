# Three hovercraft (thesis section 6.3): the leader follows (91) past the
# obstacle (90) with cost (87); two followers keep r_ij = 0.1 m (90) with
# (88)/(89), in a triangle: 2 keeps to 1, 3 keeps to 1 and 2. All three go
# through the emulated camera and radio.
#   scripts/experiment hovercraft_formation_3
# The leader starts at rest on the far side of the obstacle from (91)'s start
# (as lockstep --case hovercraft_obstacle), 0.15 m off the line through the
# obstacle's centre (on it the potential has a saddle); the followers start
# in formation behind it. The reference is (91) held at its 20 s point
# (line91_hold): after 20 s, (91) climbs at 1 m/s, which leaves a 5 m arena in
# two seconds.
duration_s: 30
seed: 1
obstacles: [{center: [1.5, 1.25], radius: 0.4, P: 1}]   # (90), P of (86)
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  step_s: 0.001
  truth_hz: 100
  log: plant.csv
  vehicles:     # [u v r x y θ] (83)
    - {id: 1, model: hovercraft, initial_state: [0, 0, 0, 1.1256, 0.4179, 1.0382], parameter_seed: 1}
    - {id: 2, model: hovercraft, initial_state: [0, 0, 0, 1.0385, 0.3687, 1.0382], parameter_seed: 2}
    - {id: 3, model: hovercraft, initial_state: [0, 0, 0, 1.1247, 0.3180, 1.0382], parameter_seed: 3}
vision_emulator:
  address: 127.0.0.1:9102
  rate_hz: 25
  sigma_position_m: 0.002
  sigma_angle_rad: 0.01
  differencing: central
  delay_min_s: 0.02
  delay_max_s: 0.06      # T_SD (41)
  drop_probability: 0.0
  seed: 1
  log: vision.csv
  nodes:
    - {id: 1, address: 127.0.0.1:9110}
    - {id: 2, address: 127.0.0.1:9111}
    - {id: 3, address: 127.0.0.1:9112}
radio_bridge:
  address: 127.0.0.1:9103
  frame_hz: 50
  dac_bits: 12
  range_min_v: -10
  range_max_v: 10
  rate_limit_v_per_s: 200
  valid_commands_to_arm: 3
  command_timeout_s: 0.25  # T_cmd (2.5 periods)
  latency_s: 0.005
  loss_probability: 0.0
  seed: 1
  log: radio.csv
  channels: [{id: 1, neutral_v: [0, 0]}, {id: 2, neutral_v: [0, 0]}, {id: 3, neutral_v: [0, 0]}]
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}  # (80)
  solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
  vehicles:
    - {id: 1, role: leader, reference: {type: line91_hold}}
    - {id: 2, role: follower, neighbours: [{id: 1, r_ij: 0.1}]}
    - {id: 3, role: follower, neighbours: [{id: 1, r_ij: 0.1}, {id: 2, r_ij: 0.1}]}
