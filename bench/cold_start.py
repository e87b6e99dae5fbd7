#!/usr/bin/python3
"""Cold start of the CLI on a model: wall time and peak resident memory of `vkservo info`
and `vkservo estimate`, each a fresh process, beside `vkservo devices` (the driver alone:
what loading Vulkan and lavapipe's LLVM costs before any model). From the repository root:

    /usr/bin/python3 -m bench.cold_start --model build/paper_random.onnx [--runs 5] [--vkservo build/apps/vkservo]

Needs GNU time (/usr/bin/time, Debian's `time` package).

Prints medians over the runs as JSON on one line: seconds, peak RSS in MB, the model's
weights in MB and the peak as a multiple of them, whole and above the driver's own.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile

import cv2
import numpy as np


def measure(command: list[str]) -> tuple[float, float]:
    """Seconds and peak RSS (MB) of one fresh process. Through GNU time, not wait4 from here:
    a child's high-water mark starts at its parent's size when it execs (Linux keeps the
    larger), and this Python with OpenCV loaded is larger than the driver."""
    with tempfile.NamedTemporaryFile("r") as report:
        done = subprocess.run(["/usr/bin/time", "-f", "%e %M", "-o", report.name, *command],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if done.returncode != 0:
            raise SystemExit(f"{' '.join(command)} failed: {done.stderr}")
        seconds, kilobytes = report.read().split()[-2:]
    return float(seconds), float(kilobytes) * 1024 / 1e6


def weight_megabytes(vkservo: str, model: str) -> float:
    """The weights as `vkservo info` reports them (fp32)."""
    text = subprocess.run([vkservo, "info", "--model", model], check=True, capture_output=True, text=True).stdout
    line = next(row for row in text.splitlines() if row.startswith("device memory: weights "))
    value, unit = line.split("weights ")[1].split(",")[0].split()
    return float(value) * {"KiB": 1024, "MiB": 1 << 20, "GiB": 1 << 30}[unit] / 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", required=True)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--vkservo", default="build/apps/vkservo")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        rng = np.random.default_rng(0)
        images = [os.path.join(tmp, f"{n}.png") for n in "ab"]
        for path in images:
            cv2.imwrite(path, rng.integers(0, 255, (480, 640, 3), dtype=np.uint8))
        commands = {
            "devices": [args.vkservo, "devices"],
            "info": [args.vkservo, "info", "--model", args.model],
            "estimate": [args.vkservo, "estimate", "--model", args.model, *images, "--repeat", "1"],
        }
        measure(commands["estimate"])  # warm the page cache, the pipeline cache and the tuning record
        runs = {name: [measure(c) for _ in range(args.runs)] for name, c in commands.items()}
    weights = weight_megabytes(args.vkservo, args.model)
    result = {"model": os.path.basename(args.model), "weights_mb": round(weights, 1), "runs": args.runs}
    driver_mb = statistics.median(rss for _, rss in runs["devices"])
    for name, values in runs.items():
        seconds = statistics.median(s for s, _ in values)
        rss = statistics.median(r for _, r in values)
        result[name] = {"seconds": round(seconds, 3), "peak_rss_mb": round(rss, 1)}
        if name != "devices":
            result[name]["x_weights"] = round(rss / weights, 2)
            result[name]["x_weights_above_driver"] = round((rss - driver_mb) / weights, 2)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
