#!/usr/bin/python3
"""Plots a closed-loop step log (lockstep's closed_loop.csv): reference vs
actual path per vehicle, and the solve time per step.

usage: plot_closed_loop.py CSV PNG
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    csv_path, png_path = argv[1], argv[2]
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.stderr.write(f"plot_closed_loop: {csv_path} has no rows\n")
        return 1
    cols = rows[0].keys()
    # Position columns: x/y when the model has them, else the angle.
    planar = "x" in cols and "y" in cols
    vehicles = sorted({int(r["vehicle"]) for r in rows})
    fig, (ax_path, ax_time) = plt.subplots(1, 2, figsize=(12, 5))
    for v in vehicles:
        vr = [r for r in rows if int(r["vehicle"]) == v]
        t = [float(r["t_s"]) for r in vr]
        if planar:
            ax_path.plot([float(r["x"]) for r in vr], [float(r["y"]) for r in vr],
                         label=f"vehicle {v}")
            if vr[0]["ref_x"]:
                ax_path.plot([float(r["ref_x"]) for r in vr], [float(r["ref_y"]) for r in vr],
                             "--", color="gray", label="reference" if v == 0 else None)
        else:
            ax_path.plot(t, [float(r["theta"]) for r in vr], label=f"vehicle {v} θ")
            if vr[0]["ref_theta"]:
                ax_path.plot(t, [float(r["ref_theta"]) for r in vr], "--", color="gray",
                             label=f"reference {v}")
        ax_time.plot(t, [float(r["step_ms"]) for r in vr], label=f"vehicle {v}")
    if planar:
        ax_path.set_xlabel("x (m)")
        ax_path.set_ylabel("y (m)")
        ax_path.set_aspect("equal", adjustable="datalim")
        ax_path.set_title("path: reference (dashed) vs actual")
    else:
        ax_path.set_xlabel("t (s)")
        ax_path.set_ylabel("θ (rad)")
        ax_path.set_title("angle: reference (dashed) vs actual")
    ax_path.legend()
    ax_path.grid(True)
    ax_time.set_xlabel("t (s)")
    ax_time.set_ylabel("controller step (ms)")
    ax_time.set_yscale("log")
    ax_time.set_title("computation time per RHC step")
    ax_time.grid(True)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
