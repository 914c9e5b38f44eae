# Six wheeled vehicles in a triangular formation (Fig.88-89, a simulation in
# the thesis: all simulated, exact state, inputs applied directly) with the
# neighbour graph of Fig.7 (1: 2, 3; 3: 1, 2, 5, 6; ...): rows 1 | 2 3 |
# 4 5 6, every edge r_ij = 0.1 m. The leader tracks the circle (76) with
# (75); each follower keeps (57)/(61) to its neighbours. They start in
# formation behind the leader at (77)'s point.
# Beyond (57)/(61): the wheeled follower preset (P = K = 10, terminal
# against the neighbours at t + T, offset-free state estimate; docs/design.md) and
# edge weights that keep the front triangle 1-2-3 stiff: the two edges to
# the leader, which keeps no formation term and pulls five followers through
# them, and the edge 2-3 weigh 3. Lockstep seeds 1-5: worst edge 0.46-1.44
# cm. With the edges to the leader alone weighed, vehicles 2 and 3 now and
# then settle on one spot (edge 2-3 at 9 cm, seed 3); with none weighed the
# cluster trails the leader by 5 cm. Gauss-Newton (the preset): with the
# Hessian from gradient differences, 8 gradients an iteration, six nodes on
# two cores took 9-51 ms per solve (p50) and ran into the 50 ms budget 170
# times in a 30 s process run (docs/design.md).
# The compact form (common/config/scenario_yaml.h): one entry per vehicle;
# ports from base_port, camera and radio at their defaults.
#   scripts/experiment wheeled_formation_6 [--lockstep]
duration_s: 30
seed: 1
base_port: 9100
rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}  # (58)
solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
vehicles:   # rows 1 | 2 3 | 4 5 6, 0.1 m apart, behind (77)'s point
  - {id: 1, model: wheeled, initial_state: [2.37, 0.88, 0, 0, 0], simulated: true,
     role: leader, reference: {type: circle76}}
  - {id: 2, model: wheeled, initial_state: [2.2834, 0.93, 0, 0, 0], simulated: true, role: follower,
     neighbours: [{id: 1, r_ij: 0.1, weight: 3}, {id: 3, r_ij: 0.1, weight: 3}, {id: 4, r_ij: 0.1}, {id: 5, r_ij: 0.1}]}
  - {id: 3, model: wheeled, initial_state: [2.2834, 0.83, 0, 0, 0], simulated: true, role: follower,
     neighbours: [{id: 1, r_ij: 0.1, weight: 3}, {id: 2, r_ij: 0.1, weight: 3}, {id: 5, r_ij: 0.1}, {id: 6, r_ij: 0.1}]}
  - {id: 4, model: wheeled, initial_state: [2.1968, 0.98, 0, 0, 0], simulated: true, role: follower,
     neighbours: [{id: 2, r_ij: 0.1}, {id: 5, r_ij: 0.1}]}
  - {id: 5, model: wheeled, initial_state: [2.1968, 0.88, 0, 0, 0], simulated: true, role: follower,
     neighbours: [{id: 2, r_ij: 0.1}, {id: 3, r_ij: 0.1}, {id: 4, r_ij: 0.1}, {id: 6, r_ij: 0.1}]}
  - {id: 6, model: wheeled, initial_state: [2.1968, 0.78, 0, 0, 0], simulated: true, role: follower,
     neighbours: [{id: 3, r_ij: 0.1}, {id: 5, r_ij: 0.1}]}
