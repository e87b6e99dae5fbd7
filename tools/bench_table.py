#!/usr/bin/env python3
"""Turns a Google Benchmark JSON file (with repetitions) into the Markdown table of
docs/benchmarks.md: the median device time of each benchmark and its rates.

    tools/bench_table.py docs/bench/kernels-lavapipe.json
"""
import json
import sys


def main(path: str) -> None:
    with open(path) as f:
        data = json.load(f)
    rows = [b for b in data["benchmarks"] if b.get("aggregate_name", "median") == "median"]
    context = data["context"]
    print(f"Run {context['date']} on {context.get('host_name', '?')}, "
          f"{context['num_cpus']} CPUs; medians of {rows[0].get('repetitions', 1) if rows else 0} repetitions.\n")
    print("| benchmark | device time (ms) | GFLOP/s | GB/s |")
    print("|---|---:|---:|---:|")
    for b in rows:
        name = b["run_name"].replace("/min_time:0.500", "").replace("/manual_time", "")
        rates = [b.get(key) for key in ("GFLOP/s", "GB/s")]
        cells = ["" if r is None else f"{r:.2f}" for r in rates]
        print(f"| {name} | {b['real_time']:.3f} | {cells[0]} | {cells[1]} |")

if __name__ == "__main__":
    main(sys.argv[1])
