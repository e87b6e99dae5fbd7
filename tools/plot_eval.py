#!/usr/bin/python3
"""Plots of a `vkservo eval` run: the fraction of test pairs whose error is below a
threshold (per axis, per connector) and box plots of the per-axis errors.

    /usr/bin/python3 tools/plot_eval.py EVAL_DIR [METHOD]   # writes EVAL_DIR/thresholds.png, boxplots.png

METHOD picks the estimates of single_shot.csv: one_order (default: the network as the
paper runs it), both_orders or known_tilt (see `vkservo eval --help`); other than the
default, the files are named thresholds-METHOD.png and boxplots-METHOD.png.
"""
import csv
import gzip
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

AXES = ["x_mm", "y_mm", "z_mm", "roll_deg", "pitch_deg", "yaw_deg"]


def main(directory: Path, method: str = "one_order") -> None:
    errors = defaultdict(list)
    held = set()
    plain = directory / "single_shot.csv"  # docs/eval keeps it gzipped (4 MB of text)
    with (open(plain) if plain.exists() else gzip.open(directory / "single_shot.csv.gz", "rt")) as f:
        for row in csv.DictReader(f):
            if row.get("method", method) != method:
                continue
            errors[row["connector"]].append([float(row[a]) for a in AXES])
            if row["held_out"] == "1":
                held.add(row["connector"])
    names = sorted(errors)
    data = {n: np.array(errors[n]) for n in names}

    fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharey=True)
    for k, axis in enumerate(AXES):
        ax = axes[k // 3][k % 3]
        limit = 3.0 if axis.endswith("mm") else 2.0
        thresholds = np.linspace(0, limit, 200)
        for n in names:
            values = data[n][:, k]
            ax.plot(thresholds, [(values <= t).mean() for t in thresholds],
                    label=n + (" (held out)" if n in held else ""), linestyle="--" if n in held else "-")
        ax.set_title(axis.replace("_", " (") + ")")
        ax.set_xlabel("threshold")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("fraction of test pairs below")
    axes[1][0].set_ylabel("fraction of test pairs below")
    axes[0][2].legend(fontsize=7)
    fig.suptitle(f"single-shot error ({method}): pass rate versus threshold")
    fig.tight_layout()
    suffix = "" if method == "one_order" else "-" + method
    fig.savefig(directory / f"thresholds{suffix}.png", dpi=90)

    fig, axes = plt.subplots(1, 6, figsize=(16, 4))
    for k, axis in enumerate(AXES):
        axes[k].boxplot([data[n][:, k] for n in names], labels=names, showfliers=False)
        axes[k].set_title(axis.replace("_", " (") + ")")
        axes[k].tick_params(axis="x", labelsize=7, rotation=90)
    fig.suptitle(f"single-shot per-axis absolute error per connector ({method}; whiskers 1.5 IQR, outliers hidden)")
    fig.tight_layout()
    fig.savefig(directory / f"boxplots{suffix}.png", dpi=90)
    print(f"wrote {directory / f'thresholds{suffix}.png'} and {directory / f'boxplots{suffix}.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]), *sys.argv[2:3])
