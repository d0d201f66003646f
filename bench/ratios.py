#!/usr/bin/env python3
"""Steps-per-second ratios from one Google Benchmark JSON run of bench_mujoco.

    ./build/bin/bench_mujoco --benchmark_format=json --benchmark_repetitions=3 > mj.json
    python3 bench/ratios.py mj.json

Benchmarks are named FAMILY/ENGINE/N (e.g. rk4/mujoco/100); with repetitions the median is used.
Prints a Markdown table: per family and N, both engines' steps per second and mjm's ratio.
"""
import json
import sys
from collections import defaultdict


def main(path):
    with open(path) as f:
        runs = json.load(f)["benchmarks"]
    rate = defaultdict(dict)
    for r in runs:
        if r.get("run_type") == "aggregate" and r.get("aggregate_name") != "median":
            continue
        name = r.get("run_name", r["name"])
        parts = name.split("/")
        if len(parts) != 3:
            continue
        family, engine, n = parts
        rate[(family, int(n))][engine] = r["items_per_second"]
    print("| integrator | N | MuJoCo steps/s | mjm steps/s | mjm / MuJoCo |")
    print("|---|---:|---:|---:|---:|")
    worst = None
    for (family, n), e in sorted(rate.items()):
        if "mujoco" not in e or "mjm" not in e:
            continue
        ratio = e["mjm"] / e["mujoco"]
        worst = ratio if worst is None else min(worst, ratio)
        print(f"| {family} | {n} | {e['mujoco']:.4g} | {e['mjm']:.4g} | {ratio:.2f}x |")
    if worst is not None:
        print(f"\nsmallest ratio: {worst:.2f}x")


if __name__ == "__main__":
    main(sys.argv[1])
