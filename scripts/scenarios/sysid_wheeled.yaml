# Wheeled vehicle step tests of section 3.2 as open-loop runs through the
# radio, plant and camera: one vehicle (parameter_seed 1) run four times side
# by side, one data set each, inputs zero until 5 s:
#   1 IC#3 (translation): U_L = U_R = 0.4 V, θ = 1.55 rad
#   2 IC#4 (rotation): U_L = 0.4 V, U_R = -0.4 V, θ = 0.45 rad
#   3 IC#5 (validation): U_L = U_R = 0.5 sin(0.3 t) V from t = 0
#   4 IC#6 (validation): U_L = 0.7 V, U_R = 0.5 V, θ = 1.6 rad
# The thesis's IC#1, IC#2 and IC#5 are motor-alone tests on a rig, which the
# testbed does not have; IC#5's input is applied to the vehicle here.
# Identify with
#   scripts/experiment sysid_wheeled --lockstep --out runs/sysid_w
#   build/bin/sysid runs/sysid_w
duration_s: 20
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:
    - {id: 1, model: wheeled, initial_state: [1.0, 0.5, 1.55, 0, 0], parameter_seed: 1}
    - {id: 2, model: wheeled, initial_state: [2.5, 2.5, 0.45, 0, 0], parameter_seed: 1}
    - {id: 3, model: wheeled, initial_state: [3.5, 1.0, 1.57, 0, 0], parameter_seed: 1}
    - {id: 4, model: wheeled, initial_state: [4.0, 0.5, 1.6, 0, 0], parameter_seed: 1}
vision_emulator:
  address: 127.0.0.1:9102
  nodes:
    - {id: 1, address: 127.0.0.1:9110}
    - {id: 2, address: 127.0.0.1:9111}
    - {id: 3, address: 127.0.0.1:9112}
    - {id: 4, address: 127.0.0.1:9113}
radio_bridge:
  address: 127.0.0.1:9103
  channels: [{id: 1, neutral_v: [0, 0]}, {id: 2, neutral_v: [0, 0]}, {id: 3, neutral_v: [0, 0]},
             {id: 4, neutral_v: [0, 0]}]
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}
  vehicles:
    - {id: 1, role: open_loop, schedule: [{from_s: 5, volts: [0.4, 0.4]}]}    # IC#3
    - {id: 2, role: open_loop, schedule: [{from_s: 5, volts: [0.4, -0.4]}]}   # IC#4
    - {id: 3, role: open_loop, sysid: validate,                               # IC#5
       schedule: [{from_s: 0, volts: [0, 0], sine_v: [0.5, 0.5], omega_rad_s: 0.3}]}
    - {id: 4, role: open_loop, schedule: [{from_s: 5, volts: [0.7, 0.5]}], sysid: validate}  # IC#6
