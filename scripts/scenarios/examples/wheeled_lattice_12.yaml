# Twelve wheeled vehicles, simulated, in the compact form: the leader on
# the circle (76), eleven followers in rows of 3, 4 and 4 behind it, 0.1 m
# apart, each tied to the vehicles ahead of and beside it. An example of the
# form (tests/config_test.cc loads it); as a formation it is the scale
# issue's starting point, not a tuned experiment: its edges fold it (lockstep:
# the worst edge 9.1 cm off at the end, two vehicles within 0.02 cm).
# scripts/lattice_scenario.py 12 writes the lattice that holds (docs/scale.md).
#   scripts/experiment scripts/scenarios/examples/wheeled_lattice_12.yaml --lockstep
duration_s: 30
base_port: 9300
rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}
solver: {backend: ipopt}  # docs/ measured it on Ipopt; dense_lm passes its bounds too
vehicles:
  - {id: 1, model: wheeled, initial_state: [2.37, 0.88, 0, 0, 0], simulated: true, role: leader, reference: {type: circle76}}
  - {id: 2, model: wheeled, initial_state: [2.2834, 0.78, 0, 0, 0], simulated: true, role: follower, neighbours: [{id: 1, r_ij: 0.1323}]}
  - {id: 3, model: wheeled, initial_state: [2.2834, 0.88, 0, 0, 0], simulated: true, role: follower, neighbours: [{id: 1, r_ij: 0.0866}, {id: 2, r_ij: 0.1}]}
  - {id: 4, model: wheeled, initial_state: [2.2834, 0.98, 0, 0, 0], simulated: true, role: follower, neighbours: [{id: 1, r_ij: 0.1323}, {id: 3, r_ij: 0.1}]}
  - {id: 5, model: wheeled, initial_state: [2.1968, 0.73, 0, 0, 0], simulated: true, role: follower, neighbours: [{id: 2, r_ij: 0.1}]}
  - {id: 6, model: wheeled, initial_state: [2.1968, 0.83, 0, 0, 0], simulated: true, role: follower, neighbours: [{id: 2, r_ij: 0.1}, {id: 3, r_ij: 0.1}, {id: 5, r_ij: 0.1}]}
  - {id: 7, model: wheeled, initial_state: [2.1968, 0.93, 0, 0, 0], simulated: true, role: follower, neighbours: [{id: 3, r_ij: 0.1}, {id: 4, r_ij: 0.1}, {id: 6, r_ij: 0.1}]}
  - {id: 8, model: wheeled, initial_state: [2.1968, 1.03, 0, 0, 0], simulated: true, role: follower, neighbours: [{id: 4, r_ij: 0.1}, {id: 7, r_ij: 0.1}]}
  - {id: 9, model: wheeled, initial_state: [2.1102, 0.73, 0, 0, 0], simulated: true, role: follower, neighbours: [{id: 5, r_ij: 0.0866}, {id: 6, r_ij: 0.1323}]}
  - {id: 10, model: wheeled, initial_state: [2.1102, 0.83, 0, 0, 0], simulated: true, role: follower, neighbours: [{id: 5, r_ij: 0.1323}, {id: 6, r_ij: 0.0866}, {id: 7, r_ij: 0.1323}, {id: 9, r_ij: 0.1}]}
  - {id: 11, model: wheeled, initial_state: [2.1102, 0.93, 0, 0, 0], simulated: true, role: follower, neighbours: [{id: 6, r_ij: 0.1323}, {id: 7, r_ij: 0.0866}, {id: 8, r_ij: 0.1323}, {id: 10, r_ij: 0.1}]}
  - {id: 12, model: wheeled, initial_state: [2.1102, 1.03, 0, 0, 0], simulated: true, role: follower, neighbours: [{id: 7, r_ij: 0.1323}, {id: 8, r_ij: 0.0866}, {id: 11, r_ij: 0.1}]}
