#!/usr/bin/python3
"""Prints solver_bench's JSON output as a table.

usage: build/bin/solver_bench --benchmark_format=json | scripts/bench_table.py
"""
import json
import sys


def main():
    data = json.load(sys.stdin)
    cols = ["median_ms", "p99_ms", "steady_p99_ms", "max_ms", "iterations", "rms_m"]
    print(f"{'benchmark':<28}" + "".join(f"{c:>15}" for c in cols) + f"{'formation_m':>15}")
    for b in data["benchmarks"]:
        name = b["name"].replace("/iterations:1", "")
        row = "".join(f"{b[c]:>15.4g}" for c in cols)
        form = f"{b['formation_error_m']:>15.4g}" if "formation_error_m" in b else f"{'':>15}"
        print(f"{name:<28}{row}{form}")
    names = {b["name"].replace("/iterations:1", ""): b for b in data["benchmarks"]}
    if "NaiveIpopt" in names and "WheeledLeader" in names:
        ratio = names["NaiveIpopt"]["median_ms"] / names["WheeledLeader"]["median_ms"]
        print(f"\nNaiveIpopt / WheeledLeader median: {ratio:.1f}x")
    if "Follower/4" in names and "Follower/1" in names:
        ratio = names["Follower/4"]["median_ms"] / names["Follower/1"]["median_ms"]
        print(f"Follower/4 / Follower/1 median: {ratio:.2f}x")


if __name__ == "__main__":
    main()
