# The computation-time test of Fig.102: one hovercraft under the camera and
# radio tracks a trajectory alone (no formation), with (80): N_c = 4, N_i =
# 50, δ = 0.1 s, T = 1 s, cost (87) without an obstacle. Run it as processes
# for the measured solve times (lockstep models them).
#   scripts/experiment compute_time [--lockstep]
duration_s: 20
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:
    - {id: 1, model: hovercraft, initial_state: [0, 0, 0, 2.5, 2.75, 0], parameter_seed: 1}  # on (91)'s start
vision_emulator:  # camera defaults: 25 Hz, σ 2 mm / 0.01 rad, central differences, delay 20-60 ms (T_SD (41))
  address: 127.0.0.1:9102
  nodes:
    - {id: 1, address: 127.0.0.1:9110}
radio_bridge:  # radio defaults: 50 Hz frames, 12-bit D/A over ±10 V, 200 V/s, T_cmd 0.25 s, 5 ms latency
  address: 127.0.0.1:9103
  channels: [{id: 1, neutral_v: [0, 0]}]
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}  # (80)
  solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
  vehicles:
    - {id: 1, role: leader, reference: {type: line91}}
