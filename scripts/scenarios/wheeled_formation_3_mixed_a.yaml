# Mixed reality (Fig.96-97): the leader is a vehicle under the camera and
# radio, tracking the circle (76) with (75); followers 2 and 3 are simulated
# vehicles (exact state, inputs applied directly) keeping r_ij = 0.1 m in a
# triangle with P = K = 1.5 (79). All three start at (77).
#   scripts/experiment wheeled_formation_3_mixed_a
duration_s: 30
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  step_s: 0.001
  truth_hz: 100
  log: plant.csv
  vehicles:      # (77)
    - {id: 1, model: wheeled, initial_state: [2.37, 0.88, 0, 0, 0], parameter_seed: 1}
    - {id: 2, model: wheeled, initial_state: [2.37, 0.88, 0, 0, 0], parameter_seed: 2, simulated: true}
    - {id: 3, model: wheeled, initial_state: [2.37, 0.88, 0, 0, 0], parameter_seed: 3, simulated: true}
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
  channels: [{id: 1, neutral_v: [0, 0]}]   # the simulated vehicles need none
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}  # (58)
  solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
  vehicles:
    - {id: 1, role: leader, reference: {type: circle76}}
    - {id: 2, role: follower, neighbours: [{id: 1, r_ij: 0.1}],
       weights: {formation_weight: 1.5, formation_terminal_weight: 1.5}}     # (79)
    - {id: 3, role: follower, neighbours: [{id: 1, r_ij: 0.1}, {id: 2, r_ij: 0.1}],
       weights: {formation_weight: 1.5, formation_terminal_weight: 1.5}}
