#!/usr/bin/python3
"""Writes a scenario with N wheeled vehicles to stdout, for measuring how many
nodes a machine runs without missing step deadlines:

  scripts/scale_scenario.py N [--backend ipopt|dense_lm] > /tmp/chain.yaml
  scripts/experiment /tmp/chain.yaml

The leader tracks the circle (76) with (75); follower i keeps r_ij = 0.1 m to
vehicle i - 1 ((57)/(61)), a chain, so every node solves a problem of the same
size as in wheeled_formation_2. All vehicles are simulated (exact state,
inputs applied directly), as the thesis's formation simulations; they start in
a line behind the leader at (77)'s point. Ports: 9100-9103 for the testbed,
9110 + i - 1 for node i. --backend sets every vehicle's solver backend
(default: dense_lm, whose closed loop on these chains matches Ipopt's or
costs less since its cold solves try several guesses: docs/scale.md).
"""
import sys


def main():
    args = sys.argv[1:]
    backend = None  # the scenario's default: dense_lm
    if len(args) == 3 and args[1] == "--backend" and args[2] in ("ipopt", "dense_lm"):
        backend = args[2]
        args = args[:1]
    if len(args) != 1 or not args[0].isdigit() or not 1 <= int(args[0]) <= 80:
        sys.exit("usage: scale_scenario.py N [--backend ipopt|dense_lm]   (1 <= N <= 80 vehicles)")
    n = int(args[0])
    # The compact form (docs/scenarios.md): ports from base_port, camera and
    # radio at their defaults, parameter seeds = ids.
    out = [f"# {n} wheeled vehicles in a chain (scripts/scale_scenario.py {n}).",
           "duration_s: 30", "seed: 1", "base_port: 9100",
           "rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}",
           *([f"solver: {{backend: {backend}}}"] if backend else []),
           "vehicles:",
           "  - {id: 1, model: wheeled, initial_state: [2.37, 0.88, 0, 0, 0], simulated: true,"
           f" role: leader, reference: {{type: circle76}}}}"]
    for i in range(2, n + 1):
        x = 2.37 - 0.1 * (i - 1)
        out.append(f"  - {{id: {i}, model: wheeled, initial_state: [{x:.2f}, 0.88, 0, 0, 0], simulated: true,"
                   f" role: follower, neighbours: [{{id: {i - 1}, r_ij: 0.1}}]}}")
    print("\n".join(out))


if __name__ == "__main__":
    main()
