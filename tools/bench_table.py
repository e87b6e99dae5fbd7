#!/usr/bin/env python3
"""Turns a Google Benchmark JSON file (with repetitions) into the Markdown table of
docs/benchmarks.md: the median device time of each benchmark and its rates; with
--fastest and the two drivers' kernel files, the per-layer table of docs/benchmarks.md
(each fp32 layer's fastest variant on each driver, and the portable kernel's time).

    tools/bench_table.py docs/bench/kernels-lavapipe.json
    tools/bench_table.py --fastest build/bench-results/kernels-mesa22.json build/bench-results/kernels-mesa25.json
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
        to_ms = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ms")]
        time = "" if native else f"{b['real_time'] * to_ms:.3f}"
        cells = ["" if r is None else f"{r:.2f}" for r in (flops, bytes_)]
        layer = name.startswith("paper")  # paper/, paper-fp16-weights/, paper-fp16/
        print(f"| {name} | {time} | {cells[0]} | {cells[1]} | "
              f"{share(flops, fma_native) if layer else ''} | {share(flops, fma_driver) if layer else ''} | "
              f"{share(bytes_, read_native) if layer else ''} | {share(bytes_, read_texel) if layer else ''} |")


def fastest(paths: list[str]) -> None:
    """Per fp32 layer (paper/LAYER/VARIANT/INPUT): each file's fastest variant, then the first file's portable."""
    tables = []
    for path in paths:
        layers = {}
        with open(path) as f:
            for b in json.load(f)["benchmarks"]:
                if b.get("aggregate_name") != "median" or not b["run_name"].startswith("paper/"):
                    continue
                _, layer, variant, shape = b["run_name"].split("/")[:4]
                layers.setdefault((layer, shape), {})[variant] = b
        tables.append(layers)
    heads = " | ".join(f"{name} fastest | ms | GFLOP/s | GB/s" for name in ("22.3", "25.0")[:len(paths)])
    print(f"| layer | input | {heads} | 22.3 portable ms |")
    print("|---|---|" + "---|---:|---:|---:|" * len(paths) + "---:|")
    for key in tables[0]:
        cells = []
        for layers in tables:
            variants = layers.get(key, {})
            if not variants:
                cells.append("- | | | ")
                continue
            name, b = min(variants.items(), key=lambda item: item[1]["real_time"])
            cells.append(f"{name} | {b['real_time']:.2f} | {b.get('GFLOP/s', 0):.1f} | {b.get('GB/s', 0):.1f}")
        portable = tables[0][key].get("portable")
        print(f"| {key[0]} | {key[1]} | {' | '.join(cells)} | {portable['real_time']:.1f} |" if portable else
              f"| {key[0]} | {key[1]} | {' | '.join(cells)} | |")


if __name__ == "__main__":
    if sys.argv[1] == "--fastest":
        fastest(sys.argv[2:])
    else:
        main(sys.argv[1])
