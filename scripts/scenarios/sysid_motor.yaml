# Motor step tests of section 3.2.1 on the rig of Fig.19: each motor off the
# vehicle, its wheel free, the camera watching a cross bar on the wheel (the
# wheel's angle φ, seen as a heading). Open loop through the radio, plant and
# camera; one left and one right motor (parameter_seed 1), each run three
# times side by side, input zero until 5 s:
#   1, 4 IC#1: U = 0.2 V          (left, right)
#   2, 5 IC#2: U = 0.3 V
#   3, 6 IC#5 (validation): U = 0.5 sin(0.3 t) V from t = 0
# Identify with
#   scripts/experiment sysid_motor --lockstep --out runs/sysid_m
#   build/bin/sysid runs/sysid_m          # Tables 1 and 2 in runs/sysid_m/sysid.md
duration_s: 20
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:
    - {id: 1, model: motor, side: left, initial_state: [0, 0], parameter_seed: 1}
    - {id: 2, model: motor, side: left, initial_state: [0, 0], parameter_seed: 1}
    - {id: 3, model: motor, side: left, initial_state: [0, 0], parameter_seed: 1}
    - {id: 4, model: motor, side: right, initial_state: [0, 0], parameter_seed: 1}
    - {id: 5, model: motor, side: right, initial_state: [0, 0], parameter_seed: 1}
    - {id: 6, model: motor, side: right, initial_state: [0, 0], parameter_seed: 1}
vision_emulator:
  address: 127.0.0.1:9102
  nodes:
    - {id: 1, address: 127.0.0.1:9110}
    - {id: 2, address: 127.0.0.1:9111}
    - {id: 3, address: 127.0.0.1:9112}
    - {id: 4, address: 127.0.0.1:9113}
    - {id: 5, address: 127.0.0.1:9114}
    - {id: 6, address: 127.0.0.1:9115}
radio_bridge:
  address: 127.0.0.1:9103
  channels: [{id: 1, neutral_v: [0]}, {id: 2, neutral_v: [0]}, {id: 3, neutral_v: [0]},
             {id: 4, neutral_v: [0]}, {id: 5, neutral_v: [0]}, {id: 6, neutral_v: [0]}]
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}
  vehicles:
    - {id: 1, role: open_loop, schedule: [{from_s: 5, volts: [0.2]}]}   # IC#1, left
    - {id: 2, role: open_loop, schedule: [{from_s: 5, volts: [0.3]}]}   # IC#2, left
    - {id: 3, role: open_loop, sysid: validate,                         # IC#5, left
       schedule: [{from_s: 0, volts: [0], sine_v: [0.5], omega_rad_s: 0.3}]}
    - {id: 4, role: open_loop, schedule: [{from_s: 5, volts: [0.2]}]}   # IC#1, right
    - {id: 5, role: open_loop, schedule: [{from_s: 5, volts: [0.3]}]}   # IC#2, right
    - {id: 6, role: open_loop, sysid: validate,                         # IC#5, right
       schedule: [{from_s: 0, volts: [0], sine_v: [0.5], omega_rad_s: 0.3}]}
