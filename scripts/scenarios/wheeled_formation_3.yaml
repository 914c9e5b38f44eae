# Three wheeled vehicles in a triangle (Fig.86-87, a simulation in the
# thesis): all simulated (exact state, inputs applied directly). The leader
# tracks the circle (76) with (75); follower 2 keeps r_ij = 0.1 m to 1,
# follower 3 to 1 and 2 (57)/(61). All three start at the same point (77);
# the formation term is smoothed at zero distance (FormationTerm), so that
# start is well defined. wheeled_formation_3_camera runs them through the
# camera and radio.
# The followers use the wheeled follower preset, beyond (61): P = K = 10 and
# the terminal term against the neighbours at t + T, with the offset-free
# state estimate (docs/design.md). From the coincident start a follower turns its
# plan round in its first steps, where Gauss-Newton needs 35-40 iterations
# (a missed deadline): these followers solve with the Hessian from gradient
# differences. Lockstep seeds 1-3: worst edge 0.22-1.68 cm.
#   scripts/experiment wheeled_formation_3 [--lockstep]
duration_s: 30                   # s of experiment (global t = 0 .. 30)
seed: 1                          # seeds the lockstep network; the camera and radio have their own
base_port: 9100                  # clock_master 9100, plant_sim 9101, vision 9102, radio 9103, nodes 9110+
rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}  # T, δ, N_c, N_i (58)
solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
vehicles:                        # (77): all three start at one point
  - {id: 1, model: wheeled, initial_state: [2.37, 0.88, 0, 0, 0], simulated: true,
     role: leader, reference: {type: circle76}}
  - {id: 2, model: wheeled, initial_state: [2.37, 0.88, 0, 0, 0], simulated: true,
     role: follower, neighbours: [{id: 1, r_ij: 0.1}], solver: {hessian: gradient_differences}}
  - {id: 3, model: wheeled, initial_state: [2.37, 0.88, 0, 0, 0], simulated: true,
     role: follower, neighbours: [{id: 1, r_ij: 0.1}, {id: 2, r_ij: 0.1}],
     solver: {hessian: gradient_differences}}
