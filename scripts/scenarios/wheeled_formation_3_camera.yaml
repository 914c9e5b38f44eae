# Three wheeled vehicles in a triangle as wheeled_formation_3 (Fig.86), but
# all through the emulated camera and radio, as on the testbed (beyond the
# thesis, whose Fig.84-89 are simulations): the leader tracks the circle
# (76) with (75); follower 2 keeps r_ij = 0.1 m to 1, follower 3 to 1 and 2
# (57)/(61). Three real vehicles cannot start at one point, as (77) puts
# them: the leader starts at (77), the followers in their places of the
# triangle behind it (through the camera the coincident start made follower
# 2 chase the leader's full-speed reverse from a random side, and its solves
# took 40-50 iterations for 2 s: 40 missed deadlines at seed 2). The
# followers solve with the Hessian from gradient differences, as in
# wheeled_formation_3 (with Gauss-Newton one 39-iteration solve at 0.2 s,
# seed 2).
#   scripts/experiment wheeled_formation_3_camera [--lockstep]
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
    - {id: 2, model: wheeled, initial_state: [2.2834, 0.93, 0, 0, 0], parameter_seed: 2}
    - {id: 3, model: wheeled, initial_state: [2.2834, 0.83, 0, 0, 0], parameter_seed: 3}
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
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}  # (58)
  solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
  vehicles:
    - {id: 1, role: leader, reference: {type: circle76}}
    - {id: 2, role: follower, neighbours: [{id: 1, r_ij: 0.1}],
       solver: {hessian: gradient_differences}}
    - {id: 3, role: follower, neighbours: [{id: 1, r_ij: 0.1}, {id: 2, r_ij: 0.1}],
       solver: {hessian: gradient_differences}}
