# The circle experiment of Fig.95: one vehicle under the camera and radio
# tracks (76), the circle (59) with the desired angle θ_D of (66), with Q = R
# = diag(1.0, 1.2, 0.5, 0, 0) (75) (the 0.5 on θ weighs (66)) and (58), from
# (74). The two experiments differ only in the start ((73), (74)).
#   scripts/experiment wheeled_circle_exp2 [--lockstep]
duration_s: 30
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:
    - {id: 1, model: wheeled, initial_state: [2.1021, 1.0364, 0, 0, 0], parameter_seed: 1}  # (74)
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
    - {id: 1, role: leader, reference: {type: circle76}}   # (76), weights (75)
