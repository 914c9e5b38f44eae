# Fan tests of section 4.2.1 on the bench: one ducted fan's motor off the
# hovercraft, the FM controller's voltage U_h in, the meter's reading of the
# motor's average voltage out (the plant log's s0; the camera sees no
# bench). Open loop through the radio and plant; one tail and one main fan
# (parameter_seed 1), input zero until 5 s:
#   1 IC#7, tail: U_h = 1.25 V      2 IC#8, tail: U_h = -1.25 V
#   3 IC#7, main: U_h = 1.25 V      4 IC#9, main: U_h = 0.45 V
# A step holds one input level, and (48) has five coefficients: the thesis's
# steps alone do not identify them (build/bin/sysid says so per set). Not in
# the thesis: a staircase per fan, 1 s per level, which does:
#   5 tail: -1.25 V to 1.25 V in 0.125 V steps
#   6 main: 0.125 V to 1.25 V in 0.125 V steps (the main fans only push forward)
# Identify with
#   scripts/experiment sysid_fan --lockstep --out runs/sysid_f
#   build/bin/sysid runs/sysid_f          # Tables 4 and 5 in runs/sysid_f/sysid.md
duration_s: 30
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:
    - {id: 1, model: fan, side: tail, initial_state: [0], parameter_seed: 1}
    - {id: 2, model: fan, side: tail, initial_state: [0], parameter_seed: 1}
    - {id: 3, model: fan, side: main, initial_state: [0], parameter_seed: 1}
    - {id: 4, model: fan, side: main, initial_state: [0], parameter_seed: 1}
    - {id: 5, model: fan, side: tail, initial_state: [0], parameter_seed: 1}
    - {id: 6, model: fan, side: main, initial_state: [0], parameter_seed: 1}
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
    - {id: 1, role: open_loop, schedule: [{from_s: 5, volts: [1.25]}]}    # IC#7, tail
    - {id: 2, role: open_loop, schedule: [{from_s: 5, volts: [-1.25]}]}   # IC#8, tail
    - {id: 3, role: open_loop, schedule: [{from_s: 5, volts: [1.25]}]}    # IC#7, main
    - {id: 4, role: open_loop, schedule: [{from_s: 5, volts: [0.45]}]}    # IC#9, main
    - id: 5   # tail staircase
      role: open_loop
      schedule: [{from_s: 5, volts: [-1.25]}, {from_s: 6, volts: [-1.125]},
                 {from_s: 7, volts: [-1]}, {from_s: 8, volts: [-0.875]},
                 {from_s: 9, volts: [-0.75]}, {from_s: 10, volts: [-0.625]},
                 {from_s: 11, volts: [-0.5]}, {from_s: 12, volts: [-0.375]},
                 {from_s: 13, volts: [-0.25]}, {from_s: 14, volts: [-0.125]},
                 {from_s: 15, volts: [0]}, {from_s: 16, volts: [0.125]},
                 {from_s: 17, volts: [0.25]}, {from_s: 18, volts: [0.375]},
                 {from_s: 19, volts: [0.5]}, {from_s: 20, volts: [0.625]},
                 {from_s: 21, volts: [0.75]}, {from_s: 22, volts: [0.875]},
                 {from_s: 23, volts: [1]}, {from_s: 24, volts: [1.125]},
                 {from_s: 25, volts: [1.25]}]
    - id: 6   # main staircase
      role: open_loop
      schedule: [{from_s: 5, volts: [0.125]}, {from_s: 6, volts: [0.25]},
                 {from_s: 7, volts: [0.375]}, {from_s: 8, volts: [0.5]},
                 {from_s: 9, volts: [0.625]}, {from_s: 10, volts: [0.75]},
                 {from_s: 11, volts: [0.875]}, {from_s: 12, volts: [1]},
                 {from_s: 13, volts: [1.125]}, {from_s: 14, volts: [1.25]}]
