# Mixed reality, second run (Fig.98-99): as wheeled_formation_3_mixed_a (the
# leader under the camera and radio on (76) with (75), followers 2 and 3
# simulated in a triangle at r_ij = 0.1 m with P = K = 1.5 (79)), from (78).
#   scripts/experiment wheeled_formation_3_mixed_b [--lockstep]
duration_s: 30
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:
    - {id: 1, model: wheeled, initial_state: [2.45, 1.22, 0, 0, 0], parameter_seed: 1}  # (78)
    - {id: 2, model: wheeled, initial_state: [2.45, 1.22, 0, 0, 0], parameter_seed: 2, simulated: true}
    - {id: 3, model: wheeled, initial_state: [2.45, 1.22, 0, 0, 0], parameter_seed: 3, simulated: true}
vision_emulator:  # camera defaults: 25 Hz, σ 2 mm / 0.01 rad, central differences, delay 20-60 ms (T_SD (41))
  address: 127.0.0.1:9102
  nodes:
    - {id: 1, address: 127.0.0.1:9110}
    - {id: 2, address: 127.0.0.1:9111}
    - {id: 3, address: 127.0.0.1:9112}
radio_bridge:  # radio defaults: 50 Hz frames, 12-bit D/A over ±10 V, 200 V/s, T_cmd 0.25 s, 5 ms latency
  address: 127.0.0.1:9103
  channels: [{id: 1, neutral_v: [0, 0]}]
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}  # (58)
  solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
  vehicles:
    - {id: 1, role: leader, reference: {type: circle76}}
    - {id: 2, role: follower, neighbours: [{id: 1, r_ij: 0.1}],
      weights: {formation_weight: 1.5, formation_terminal_weight: 1.5}}   # (79)
    - {id: 3, role: follower, neighbours: [{id: 1, r_ij: 0.1}, {id: 2, r_ij: 0.1}],
      weights: {formation_weight: 1.5, formation_terminal_weight: 1.5}}
