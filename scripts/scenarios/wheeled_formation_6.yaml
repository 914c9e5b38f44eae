# Six wheeled vehicles in a triangular formation (Fig.88-89, a simulation in
# the thesis: all simulated, exact state, inputs applied directly) with the
# neighbour graph of Fig.7 (1: 2, 3; 3: 1, 2, 5, 6; ...): rows 1 | 2 3 |
# 4 5 6, every edge r_ij = 0.1 m. The leader tracks the circle (76) with
# (75); each follower keeps (57)/(61) to its neighbours. They start in
# formation behind the leader at (77)'s point.
# Beyond (57)/(61): the wheeled follower preset (P = K = 10, terminal
# against the neighbours at t + T, offset-free state estimate; README) and
# edge weights that keep the front triangle 1-2-3 stiff: the two edges to
# the leader, which keeps no formation term and pulls five followers through
# them, and the edge 2-3 weigh 3. Lockstep seeds 1-5: worst edge 0.46-1.44
# cm. With the edges to the leader alone weighed, vehicles 2 and 3 now and
# then settle on one spot (edge 2-3 at 9 cm, seed 3); with none weighed the
# cluster trails the leader by 5 cm. Gauss-Newton (the preset): with the
# Hessian from gradient differences, 8 gradients an iteration, six nodes on
# two cores took 9-51 ms per solve (p50) and ran into the 50 ms budget 170
# times in a 30 s process run (README).
#   scripts/experiment wheeled_formation_6 [--lockstep]
duration_s: 30
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  step_s: 0.001
  truth_hz: 100
  log: plant.csv
  vehicles:
    - {id: 1, model: wheeled, initial_state: [2.37, 0.88, 0, 0, 0], parameter_seed: 1, simulated: true}
    - {id: 2, model: wheeled, initial_state: [2.2834, 0.93, 0, 0, 0], parameter_seed: 2, simulated: true}
    - {id: 3, model: wheeled, initial_state: [2.2834, 0.83, 0, 0, 0], parameter_seed: 3, simulated: true}
    - {id: 4, model: wheeled, initial_state: [2.1968, 0.98, 0, 0, 0], parameter_seed: 4, simulated: true}
    - {id: 5, model: wheeled, initial_state: [2.1968, 0.88, 0, 0, 0], parameter_seed: 5, simulated: true}
    - {id: 6, model: wheeled, initial_state: [2.1968, 0.78, 0, 0, 0], parameter_seed: 6, simulated: true}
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
    - {id: 4, address: 127.0.0.1:9113}
    - {id: 5, address: 127.0.0.1:9114}
    - {id: 6, address: 127.0.0.1:9115}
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
  channels:
    - {id: 1, neutral_v: [0, 0]}
    - {id: 2, neutral_v: [0, 0]}
    - {id: 3, neutral_v: [0, 0]}
    - {id: 4, neutral_v: [0, 0]}
    - {id: 5, neutral_v: [0, 0]}
    - {id: 6, neutral_v: [0, 0]}
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}  # (58)
  vehicles:
    - {id: 1, role: leader, reference: {type: circle76}}
    - {id: 2, role: follower, neighbours: [{id: 1, r_ij: 0.1, weight: 3}, {id: 3, r_ij: 0.1, weight: 3}, {id: 4, r_ij: 0.1}, {id: 5, r_ij: 0.1}]}
    - {id: 3, role: follower, neighbours: [{id: 1, r_ij: 0.1, weight: 3}, {id: 2, r_ij: 0.1, weight: 3}, {id: 5, r_ij: 0.1}, {id: 6, r_ij: 0.1}]}
    - {id: 4, role: follower, neighbours: [{id: 2, r_ij: 0.1}, {id: 5, r_ij: 0.1}]}
    - {id: 5, role: follower, neighbours: [{id: 2, r_ij: 0.1}, {id: 3, r_ij: 0.1}, {id: 4, r_ij: 0.1}, {id: 6, r_ij: 0.1}]}
    - {id: 6, role: follower, neighbours: [{id: 3, r_ij: 0.1}, {id: 5, r_ij: 0.1}]}
