#!/usr/bin/python3
"""Fits lockstep's compute-time model t_c = base + per_iteration x iterations
to the steps of process runs (their node_ID.csv: solve_ms, iterations), per
node and over all of them, by least squares.

usage: scripts/fit_compute_model.py RUN_DIR...
    scripts/experiment wheeled_formation_3_camera --duration 12 --out runs/cal_w
    scripts/experiment hovercraft_formation_3 --duration 12 --out runs/cal_h
    scripts/fit_compute_model.py runs/cal_w runs/cal_h
"""
import csv
import pathlib
import sys

import numpy as np


def fit(its, ms):
    A = np.column_stack([np.ones(len(its)), its])
    base, per = np.linalg.lstsq(A, ms, rcond=None)[0]
    return base, per


def main():
    if len(sys.argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    all_its, all_ms = [], []
    for d in sys.argv[1:]:
        for f in sorted(pathlib.Path(d).glob("node_*[0-9].csv")):
            rows = list(csv.DictReader(open(f)))
            its = np.array([float(r["iterations"]) for r in rows])
            ms = np.array([float(r["solve_ms"]) for r in rows])
            if len(rows) < 3:
                continue
            base, per = fit(its, ms)
            print(f"{f}: base {base:.2f} ms, {per:.2f} ms per iteration ({len(rows)} steps)")
            all_its += list(its)
            all_ms += list(ms)
    if not all_its:
        sys.stderr.write("fit_compute_model: no node logs with steps\n")
        return 1
    base, per = fit(np.array(all_its), np.array(all_ms))
    print(f"all: compute_base_s: {base * 1e-3:.4f}, compute_per_iteration_s: {per * 1e-3:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
