#!/usr/bin/python3
"""Writes a scenario with a triangular lattice of N wheeled vehicles behind the
leader to stdout (the compact form, docs/scenarios.md):

  scripts/lattice_scenario.py N [--mode decentralized|neighbourhood|centralized]
                                [--backend ipopt|dense_lm] [--duration S] [--literal]
                                [--edges ahead|all] [--form displacement|distance]
                                [--rows-along y|x] [--start circle|77] [--ramp S]
                                > /tmp/lattice.yaml
  scripts/experiment /tmp/lattice.yaml --lockstep

The leader tracks the circle (76) with (75). The followers fill rows behind it, row r holding r + 1 vehicles 0.1 m apart, rows
sqrt(3)/2 · 0.1 m apart. All vehicles are simulated (exact state, inputs
applied directly), as the thesis's formation simulations. Ports: base_port
9100 (9110 + i - 1 for node i; scripts/experiment --port-base moves them).

By default the lattice is one that holds at any size (docs/scale.md):
  - the leader starts on (76) at its t = 0 point (2.35, 1.2), and the
    reference starts from rest: its speed ramps up over 2 s (`ramp_s: 2`);
  - every vehicle heads along +y, the circle's direction at t = 0, and the
    rows lie behind the leader along -y;
  - each follower keeps edges only to the vehicles 0.1 m from it in the row
    ahead (a directed graph: nobody is held back by the vehicles behind it);
  - each edge is in the displacement form, `offset: [dx, dy]` = p_i - p_j at
    the start (FormationTerm), not a distance;
  - the file names no solver backend, so the scenario's defaults hold: the
    nodes on the dense backend (dense_lm), whose answers on these lattices
    match Ipopt's (closed-loop cost within 1.6 % at 3-48) at a fraction of
    its step time, and a centralized controller on Ipopt, which is the
    faster of the two on the joint problem at 48 (docs/scale.md).
    --backend puts every vehicle, and so a centralized controller too, on one.
--literal writes the lattice as first tried, with the thesis's formation
(57) taken literally: everyone heading +x with the rows along -x, every pair
0.1 m apart an edge of both vehicles' costs, r_ij = 0.1 m (as
wheeled_formation_6's lattice of six), the leader at (77)'s point (2.37,
0.88) and (76) running from t = 0. It is --edges all --form distance
--rows-along x --start 77 --ramp 0; each can be set alone.
"""
import argparse
import math
import sys

SPACING_M = 0.1
ROW_M = SPACING_M * math.sqrt(3) / 2
STARTS = {"circle": (2.35, 1.2),  # (76) at t = 0
          "77": (2.37, 0.88)}     # (77)


def lattice(n, along_x, leader):
    """Positions of n vehicles: the leader, then rows behind it (along -x or -y)."""
    pts = [leader]
    r = 1
    while len(pts) < n:
        for k in range(r + 1):
            if len(pts) == n:
                break
            back, side = r * ROW_M, (k - r / 2) * SPACING_M
            pts.append((leader[0] - back, leader[1] + side) if along_x
                       else (leader[0] + side, leader[1] - back))
        r += 1
    return pts


def edges(pts, i, all_pairs, distance, along_x):
    """Follower i's neighbours: every vehicle 0.1 m away, or those of them in the row ahead."""
    near = [j for j in range(len(pts)) if j != i and abs(math.dist(pts[i], pts[j]) - SPACING_M) < 1e-6]
    axis = 0 if along_x else 1
    if not all_pairs:
        near = [j for j in near if pts[j][axis] > pts[i][axis] + 1e-6]
    if distance:
        return ", ".join(f"{{id: {j + 1}, r_ij: {SPACING_M}}}" for j in near)
    return ", ".join(f"{{id: {j + 1}, offset: [{pts[i][0] - pts[j][0]:.4f}, {pts[i][1] - pts[j][1]:.4f}]}}"
                     for j in near)


def main():
    ap = argparse.ArgumentParser(usage=__doc__)
    ap.add_argument("n", type=int)
    ap.add_argument("--mode", choices=("decentralized", "neighbourhood", "centralized"),
                    default="decentralized")
    ap.add_argument("--backend", choices=("ipopt", "dense_lm"))
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--literal", action="store_true",
                    help="--edges all --form distance --rows-along x")
    ap.add_argument("--edges", choices=("ahead", "all"))
    ap.add_argument("--form", choices=("displacement", "distance"))
    ap.add_argument("--rows-along", choices=("y", "x"))
    ap.add_argument("--start", choices=("circle", "77"))
    ap.add_argument("--ramp", type=float)
    args = ap.parse_args()
    leader = STARTS[args.start or ("77" if args.literal else "circle")]
    ramp = args.ramp if args.ramp is not None else (0.0 if args.literal else 2.0)
    if not ramp >= 0:
        ap.error(f"--ramp {args.ramp}: need >= 0 s")
    all_pairs = (args.edges or ("all" if args.literal else "ahead")) == "all"
    distance = (args.form or ("distance" if args.literal else "displacement")) == "distance"
    along_x = (args.rows_along or ("x" if args.literal else "y")) == "x"
    if not 2 <= args.n <= 80:
        ap.error(f"N = {args.n}: need 2 <= N <= 80 vehicles")
    if not args.duration > 0:
        ap.error(f"--duration {args.duration}: need > 0 s")
    pts = lattice(args.n, along_x, leader)
    heading = "0" if along_x else "1.5708"
    ramp_key = f", ramp_s: {ramp:g}" if ramp > 0 else ""
    out = [f"# A triangular lattice of {args.n} wheeled vehicles behind the leader on (76)",
           f"# (scripts/lattice_scenario.py {' '.join(sys.argv[1:])}).",
           f"duration_s: {args.duration:g}", "seed: 1", "base_port: 9100", f"mode: {args.mode}",
           "rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4, interpolation_points: 50}",
           *([f"solver: {{backend: {args.backend}}}"] if args.backend else []),
           "vehicles:",
           f"  - {{id: 1, model: wheeled, initial_state: [{leader[0]}, {leader[1]}, {heading}, 0, 0],"
           f" simulated: true, role: leader, reference: {{type: circle76{ramp_key}}}}}"]
    for i in range(1, args.n):
        out.append(f"  - {{id: {i + 1}, model: wheeled, initial_state: [{pts[i][0]:.4f}, {pts[i][1]:.4f}, {heading}, 0, 0],"
                   f" simulated: true, role: follower, neighbours: [{edges(pts, i, all_pairs, distance, along_x)}]}}")
    print("\n".join(out))


if __name__ == "__main__":
    main()
