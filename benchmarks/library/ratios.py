#!/usr/bin/env python3
"""Per-benchmark ratio new/old of two Google Benchmark JSON outputs (the median aggregate's
cpu_time when repetitions were asked for, else the single run's), and their summary.
Usage: python3 benchmarks/library/ratios.py OLD.json NEW.json"""
import json
import statistics
import sys


def times(path):
    runs = json.load(open(path))["benchmarks"]
    medians = {r["run_name"]: r["cpu_time"] for r in runs if r.get("aggregate_name") == "median"}
    if medians:
        return medians
    return {r["name"]: r["cpu_time"] for r in runs if r.get("run_type") == "iteration"}


old, new = times(sys.argv[1]), times(sys.argv[2])
rows = sorted((n, new[n] / old[n]) for n in old if n in new and old[n] > 0)
for name, ratio in rows:
    print(f"| {name} | {old[name]:.4g} | {new[name]:.4g} | {ratio:.3f} |")
ratios = [r for _, r in rows]
print(f"\n{len(ratios)} benchmarks: new/old median {statistics.median(ratios):.3f}, "
      f"min {min(ratios):.3f}, max {max(ratios):.3f}")
