#!/usr/bin/python3
"""The chart of docs/benchmarks.md: per layer of the paper's network, the device time of
each kernel variant on each lavapipe generation (log scale), from bench/run_all.sh's JSON.

    /usr/bin/python3 tools/plot_bench.py RESULTS_DIR OUT.png   # RESULTS_DIR: build/bench-results
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def medians(path: Path) -> dict:
    rows = {}
    for b in json.load(open(path))["benchmarks"]:
        if b.get("aggregate_name") != "median" or not b["run_name"].startswith("paper/"):
            continue
        _, layer, variant, _ = b["run_name"].split("/")[:4]
        rows.setdefault(layer, {})[variant] = b["real_time"]
    return rows


def main(results: Path, out: Path) -> None:
    drivers = [(d, results / f"kernels-{d}.json") for d in ("mesa22", "mesa25")]
    drivers = [(d, p) for d, p in drivers if p.exists()]
    fig, axes = plt.subplots(len(drivers), 1, figsize=(12, 4 * len(drivers)), squeeze=False)
    for ax, (driver, path) in zip(axes[:, 0], drivers):
        rows = medians(path)
        layers = list(rows)
        # The variants the bench ran (the tuner's list, from the kernel descriptors), in the order met.
        variants = list(dict.fromkeys(v for r in rows.values() for v in r if v != "-")) + ["-"]
        width = 0.8 / len(variants)
        x = np.arange(len(layers))
        for i, variant in enumerate(variants):
            times = [rows[layer].get(variant, np.nan) for layer in layers]
            if all(np.isnan(times)):
                continue
            label = "only kernel (LRN/pool: see table)" if variant == "-" else variant
            ax.bar(x + (i - (len(variants) - 1) / 2) * width, times, width, label=label)
        ax.set_yscale("log")
        ax.set_xticks(x, layers, rotation=45)
        ax.set_ylabel("device ms (log)")
        ax.set_title(f"{'Mesa 22.3' if driver == 'mesa22' else 'Mesa 25.0'} lavapipe: every kernel variant per layer")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
