# The wheeled circle of Fig.83: one vehicle tracks (59), the circle of centre
# (1.6, 1.2) m, radius 0.75 m at 1 rad/s with θ_D = 0, with Q = R =
# blockdiag(I₂, 0₃) (60) and (58). Fig.83 is a simulation: the vehicle is
# simulated (exact state, inputs applied directly). The thesis gives no
# initial state for it; this file starts from the experiments' (73). (56) has
# no input term; the preset's small effort weight (1e-4 V⁻², which keeps Ipopt
# at a few iterations in every wheeled run) is 1e-5 here, closer to it (steady
# RMS 2.1 cm in lockstep against 3.2 cm with 1e-4).
#   scripts/experiment wheeled_circle [--lockstep]
duration_s: 30
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:
    - {id: 1, model: wheeled, initial_state: [2.051, 0.815, 0, 0, 0], parameter_seed: 1, simulated: true}  # (73)
vision_emulator:  # camera defaults: 25 Hz, σ 2 mm / 0.01 rad, central differences, delay 20-60 ms (T_SD (41))
  address: 127.0.0.1:9102
  nodes:
    - {id: 1, address: 127.0.0.1:9110}
radio_bridge:  # radio defaults: 50 Hz frames, 12-bit D/A over ±10 V, 200 V/s, T_cmd 0.25 s, 5 ms latency
  address: 127.0.0.1:9103
  channels: []
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}  # (58)
  solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
  vehicles:
    - {id: 1, role: leader, reference: {type: circle76},   # (59): (76)'s positions
      weights: {tracking_q: [1, 1, 0, 0, 0], tracking_r: [1, 1, 0, 0, 0], angle_weight: 0, angle_terminal_weight: 0,
      effort_c: [1.0e-5, 1.0e-5]}}   # (60)
