# Line tracking of Fig.92, with the desired angle: (65) adds θ_D of (66), with
# Q = R = blockdiag(I₃, 0₂) (67), not yet tuned; from (71). The line (63): x_D
# = 0.25 + 0.05 t, y_D = 0.6 + 0.05 t up to 25 s, then y_D held; 35 s, so the
# last 10 s are on the held part.
#   scripts/experiment wheeled_line_angle [--lockstep]
duration_s: 35
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:
    - {id: 1, model: wheeled, initial_state: [0.021, 0.55, 0, 0, 0], parameter_seed: 1}  # (71)
vision_emulator:  # camera defaults: 25 Hz, σ 2 mm / 0.01 rad, central differences, delay 20-60 ms (T_SD (41))
  address: 127.0.0.1:9102
  nodes:
    - {id: 1, address: 127.0.0.1:9110}
radio_bridge:  # radio defaults: 50 Hz frames, 12-bit D/A over ±10 V, 200 V/s, T_cmd 0.25 s, 5 ms latency
  address: 127.0.0.1:9103
  channels: [{id: 1, neutral_v: [0, 0]}]
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}  # (58)
  solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
  vehicles:
    - {id: 1, role: leader, reference: {type: line63},
      weights: {tracking_q: [1, 1, 0, 0, 0], tracking_r: [1, 1, 0, 0, 0], angle_weight: 1, angle_terminal_weight: 1}}   # (67)
