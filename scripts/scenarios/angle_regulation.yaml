# The angle example of section 2.5 (Fig.11): two angle-only hovercraft (31),
# simulated as the thesis does (exact state, inputs applied directly). H1
# regulates its angle to θ_r = π/2 (38) with (32); H2 follows H1's shared
# plan with θ_12 = 0 (33). Start (37): r = 0, θ_1 = 0.5 rad, θ_2 = 1.0 rad;
# N_c = 3, N_i = 50, δ = 0.1 s, T = 1 s (36). The reference is a constant
# "position" holding θ_r: the angle model's position is (θ, θ).
#   scripts/experiment angle_regulation [--lockstep]
duration_s: 10
seed: 1
clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:   # (37)
    - {id: 1, model: angle, initial_state: [0, 0.5], parameter_seed: 1, simulated: true}
    - {id: 2, model: angle, initial_state: [0, 1.0], parameter_seed: 2, simulated: true}
vision_emulator:
  address: 127.0.0.1:9102
  nodes:
    - {id: 1, address: 127.0.0.1:9110}
    - {id: 2, address: 127.0.0.1:9111}
radio_bridge:
  address: 127.0.0.1:9103
  channels: []
fleet:
  rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 3, interpolation_points: 50}  # (36)
  solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
  vehicles:
    - {id: 1, role: leader, reference: {type: constant, position: [1.5707963, 1.5707963]}}  # (38)
    - {id: 2, role: follower, neighbours: [{id: 1, r_ij: 0}]}   # (33), θ_12 = 0
