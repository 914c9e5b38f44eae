#!/usr/bin/python3
"""Prints solver_bench's JSON output as a table.

usage: build/bin/solver_bench --benchmark_format=json | scripts/bench_table.py
"""
import json
import sys


def main():
    data = json.load(sys.stdin)
    cols = ["median_ms", "p99_ms", "steady_p99_ms", "max_ms", "iterations", "allocs", "rms_m"]
    print(f"{'benchmark':<36}" + "".join(f"{c:>15}" for c in cols) + f"{'formation_m':>15}")
    for b in data["benchmarks"]:
        name = b["name"].replace("/iterations:1", "")
        row = "".join(f"{b.get(c, float('nan')):>15.4g}" for c in cols)
        form = f"{b['formation_error_m']:>15.4g}" if "formation_error_m" in b else f"{'':>15}"
        print(f"{name:<44}{row}{form}")
    names = {b["name"].replace("/iterations:1", ""): b for b in data["benchmarks"]}
    # Ratios between cases of one run (the machine is noisy between runs).
    pairs = [("NaiveIpopt", "WheeledLeader/ipopt"), ("NaiveIpopt", "WheeledLeader/dense_lm"),
             ("NaiveIpopt", "WheeledLeader/ceres")]
    # Each case: the path before the lean one over the lean one (and the
    # probing oracle's share alone), the lean Ipopt over the dense backend, and
    # Ceres over the dense backend.
    cases = sorted({n.rsplit("/", 1)[0] for n in names if n.endswith("/ipopt")})
    for case in cases:
        pairs += [(f"{case}/ipopt_mumps", f"{case}/ipopt"),
                  (f"{case}/ipopt_mumps", f"{case}/ipopt_mumps_probing"),
                  (f"{case}/ipopt", f"{case}/dense_lm"),
                  (f"{case}/ceres", f"{case}/dense_lm")]
    for num, den in pairs:
        if num in names and den in names:
            print(f"{num} / {den} median: {names[num]['median_ms'] / names[den]['median_ms']:.2f}x")

if __name__ == "__main__":
    main()
