# Hovercraft step tests of section 4.2 as open-loop runs through the radio,
# plant and camera: one vehicle (parameter_seed 1) run five times side by
# side, one data set each, inputs zero until 5 s:
#   1 IC#10: U_hM = 1.5 V, U_hT = 0        3 IC#12: U_hM = 0, U_hT = 1.2 V
#   2 IC#11: U_hM = 1.7 V, U_hT = 0        4 IC#13: U_hM = 0, U_hT = -1.2 V
#   5 IC#14 (validation): U_hM = 1.4 V, U_hT = 0.7 V
# They start at rest, apart, so they never meet. Identify with
#   scripts/experiment sysid_hovercraft --lockstep --out runs/sysid_h
#   build/bin/sysid runs/sysid_h
duration_s: 20
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:
    - {id: 1, model: hovercraft, initial_state: [0, 0, 0, 0.5, 0.5, 0.785], parameter_seed: 1}
    - {id: 2, model: hovercraft, initial_state: [0, 0, 0, 0.5, 1.5, 0.785], parameter_seed: 1}
    - {id: 3, model: hovercraft, initial_state: [0, 0, 0, 2.5, 2.5, 0], parameter_seed: 1}
    - {id: 4, model: hovercraft, initial_state: [0, 0, 0, 4.0, 2.5, 0], parameter_seed: 1}
    - {id: 5, model: hovercraft, initial_state: [0, 0, 0, 1.5, 0.5, 1.2], parameter_seed: 1}
vision_emulator:
  address: 127.0.0.1:9102
  nodes:
    - {id: 1, address: 127.0.0.1:9110}
    - {id: 2, address: 127.0.0.1:9111}
    - {id: 3, address: 127.0.0.1:9112}
    - {id: 4, address: 127.0.0.1:9113}
    - {id: 5, address: 127.0.0.1:9114}
radio_bridge:
  address: 127.0.0.1:9103
  channels: [{id: 1, neutral_v: [0, 0]}, {id: 2, neutral_v: [0, 0]}, {id: 3, neutral_v: [0, 0]},
             {id: 4, neutral_v: [0, 0]}, {id: 5, neutral_v: [0, 0]}]
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}
  vehicles:
    - {id: 1, role: open_loop, schedule: [{from_s: 5, volts: [1.5, 0]}]}     # IC#10
    - {id: 2, role: open_loop, schedule: [{from_s: 5, volts: [1.7, 0]}]}     # IC#11
    - {id: 3, role: open_loop, schedule: [{from_s: 5, volts: [0, 1.2]}]}     # IC#12
    - {id: 4, role: open_loop, schedule: [{from_s: 5, volts: [0, -1.2]}]}    # IC#13
    - {id: 5, role: open_loop, schedule: [{from_s: 5, volts: [1.4, 0.7]}], sysid: validate}  # IC#14
