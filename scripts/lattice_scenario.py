#!/usr/bin/python3
"""Writes a scenario with a triangular lattice of N wheeled vehicles behind the
leader to stdout (the compact form, docs/scenarios.md):

  scripts/lattice_scenario.py N [--mode decentralized|neighbourhood|centralized]
                                [--backend ipopt|dense_lm] [--duration S] > /tmp/lattice.yaml
  scripts/experiment /tmp/lattice.yaml --lockstep

The leader starts at (77)'s point heading along +x and tracks the circle (76)
with (75). The followers fill rows behind it, row r holding r + 1 vehicles
0.1 m apart, rows sqrt(3)/2 · 0.1 m apart: every pair 0.1 m apart at the start
is an edge of both vehicles' costs, r_ij = 0.1 m ((57)/(61)), as
wheeled_formation_6's lattice of six. All vehicles are simulated (exact
state, inputs applied directly), as the thesis's formation simulations.
Ports: base_port 9100 (9110 + i - 1 for node i; scripts/experiment
--port-base moves them).
"""
import argparse
import math
import sys

SPACING_M = 0.1
LEADER = (2.37, 0.88)  # (77)


def lattice(n):
    """Positions of n vehicles: the leader, then rows behind it (−x)."""
    pts = [LEADER]
    r = 1
    while len(pts) < n:
        for k in range(r + 1):
            if len(pts) == n:
                break
            pts.append((LEADER[0] - r * SPACING_M * math.sqrt(3) / 2,
                        LEADER[1] + (k - r / 2) * SPACING_M))
        r += 1
    return pts


def main():
    ap = argparse.ArgumentParser(usage=__doc__)
    ap.add_argument("n", type=int)
    ap.add_argument("--mode", choices=("decentralized", "neighbourhood", "centralized"),
                    default="decentralized")
    ap.add_argument("--backend", choices=("ipopt", "dense_lm"))
    ap.add_argument("--duration", type=float, default=30.0)
    args = ap.parse_args()
    if not 2 <= args.n <= 80:
        ap.error(f"N = {args.n}: need 2 <= N <= 80 vehicles")
    if not args.duration > 0:
        ap.error(f"--duration {args.duration}: need > 0 s")
    pts = lattice(args.n)
    solver = f", solver: {{backend: {args.backend}}}" if args.backend else ""
    out = [f"# A triangular lattice of {args.n} wheeled vehicles behind the leader on (76)",
           f"# (scripts/lattice_scenario.py {' '.join(sys.argv[1:])}).",
           f"duration_s: {args.duration:g}", "seed: 1", "base_port: 9100", f"mode: {args.mode}",
           "rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}",
           "vehicles:",
           f"  - {{id: 1, model: wheeled, initial_state: [{LEADER[0]}, {LEADER[1]}, 0, 0, 0], simulated: true,"
           f" role: leader, reference: {{type: circle76}}{solver}}}"]
    for i in range(1, args.n):
        near = [j for j in range(args.n) if j != i and
                abs(math.dist(pts[i], pts[j]) - SPACING_M) < 1e-6]
        edges = ", ".join(f"{{id: {j + 1}, r_ij: {SPACING_M}}}" for j in near)
        out.append(f"  - {{id: {i + 1}, model: wheeled, initial_state: [{pts[i][0]:.4f}, {pts[i][1]:.4f}, 0, 0, 0],"
                   f" simulated: true, role: follower, neighbours: [{edges}]{solver}}}")
    print("\n".join(out))


if __name__ == "__main__":
    main()
