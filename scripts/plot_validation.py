#!/usr/bin/python3
"""Plots of simulated against measured responses of the held-out runs
(thesis Fig.39-46 and 75-82; rig motors: φ and ω, Fig.39-40) from build/bin/sysid's validation_ID.csv in a
run folder, and links them from its sysid.md.

usage: scripts/plot_validation.py RUN_DIR
"""
import csv
import pathlib
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    run = pathlib.Path(sys.argv[1])
    files = sorted(run.glob("validation_*.csv"))
    if not files:
        sys.stderr.write(f"plot_validation: no validation_*.csv in {run} (run build/bin/sysid first)\n")
        return 1
    links = []
    for f in files:
        rows = list(csv.DictReader(open(f)))
        t = [float(r["t_s"]) for r in rows]
        # A rig motor (no position; its θ is the wheel's angle φ, its rate ω,
        # as Fig.39-40) or a vehicle (x, y, θ and the yaw rate).
        motor = all(float(r["x"]) == 0.0 and float(r["sim_x"]) == 0.0 for r in rows)
        panels = ((("theta", "sim_theta", "φ (rad)"), ("rate", "sim_rate", "ω (rad/s)")) if motor
                  else (("x", "sim_x", "x (m)"), ("y", "sim_y", "y (m)"),
                        ("theta", "sim_theta", "θ (rad)"), ("rate", "sim_rate", "θ̇ (rad/s)")))
        fig, axes = plt.subplots(1, len(panels), figsize=(4 * len(panels), 3.5))
        for ax, (m, s, label) in zip(axes, panels):
            meas = np.array([float(r[m]) for r in rows])
            sim = np.array([float(r[s]) for r in rows])
            ax.plot(t, meas, lw=1, label="measured (camera)")
            ax.plot(t, sim, "--", lw=1, label="simulated (identified)")
            ax.set_xlabel("t (s)")
            ax.set_ylabel(label)
        axes[0].legend(fontsize=7)
        vehicle = f.stem.split("_")[-1]
        fig.suptitle(f"validation run, vehicle {vehicle}")
        fig.tight_layout()
        png = run / f"validation_{vehicle}.png"
        fig.savefig(png, dpi=110)
        plt.close(fig)
        links.append(f"![validation, vehicle {vehicle}]({png.name})")
    md = run / "sysid.md"
    if md.exists():
        text = md.read_text()
        extra = [l for l in links if l not in text]
        if extra:
            md.write_text(text + "\n## Validation plots\n\n" + "\n\n".join(extra) + "\n")
    print(f"plot_validation: {len(links)} plots in {run}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
