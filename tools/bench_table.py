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
    rows = [b for b in data["benchmarks"] if b.get("aggregate_name", "median") == "median"
            and b.get("run_type") != "aggregate" or b.get("aggregate_name") == "median"]
    context = data["context"]
    print(f"Run {context['date']} on {context.get('host_name', '?')}, "
          f"{context['num_cpus']} CPUs; medians of {rows[0].get('repetitions', 1) if rows else 0} repetitions.\n")

    def name_of(b):
        return (b["run_name"].replace("/min_time:0.500", "").replace("/manual_time", "")
                .replace("/iterations:3", "").replace("/real_time", ""))

    # The peaks of the same run: each layer as a share of the silicon's and the driver's.
    peaks = {name_of(b): b for b in rows}

    def peak(name, key):
        return peaks.get(name, {}).get(key)
    fma_native, fma_driver = peak("native/fma_avx2", "GFLOP/s"), peak("roofline/peak_fma", "GFLOP/s")
    read_native, read_texel = peak("native/read", "GB/s"), peak("roofline/texel_read", "GB/s")

    def share(value, of):
        return "" if value is None or not of else f"{100 * value / of:.0f}%"

    print("| benchmark | device time (ms) | GFLOP/s | GB/s | % native AVX2 FMA | % driver FMA | "
          "% native read | % driver texel read |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for b in rows:
        name = name_of(b)
        flops, bytes_ = b.get("GFLOP/s"), b.get("GB/s")
        native = name.startswith("native/")  # rates only: their time is not a device time
        time = "" if native else f"{b['real_time']:.3f}"
        cells = ["" if r is None else f"{r:.2f}" for r in (flops, bytes_)]
        layer = name.startswith("paper")  # paper/, paper-fp16-weights/, paper-fp16/
        print(f"| {name} | {time} | {cells[0]} | {cells[1]} | "
              f"{share(flops, fma_native) if layer else ''} | {share(flops, fma_driver) if layer else ''} | "
              f"{share(bytes_, read_native) if layer else ''} | {share(bytes_, read_texel) if layer else ''} |")


if __name__ == "__main__":
    main(sys.argv[1])
