#!/usr/bin/python3
"""How much of each pose axis the connector's image position, size and angle explain.

    /usr/bin/python3 tools/observability.py build/data1k/A1 [--samples 600]

For a dataset of a blue (A) connector, segments the connector body in every image,
measures its centre (u, v), length and angle (cv2.minAreaRect), and fits each label axis
(x, y, z in mm; roll, pitch, yaw in degrees of T_d2e) by least squares on those four
numbers. The residual next to the axis's own spread says what a network could learn from
where the connector appears alone, and what it must read from subtler cues (the plane's
perspective). On the simulator yaw, z, roll and pitch are explained by them, x and y are
not: a camera near the tool axis sees a sideways move and a tilt as the same image shift.
"""
from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

import cv2
import numpy as np

AXES = ["x mm", "y mm", "z mm", "roll deg", "pitch deg", "yaw deg"]


def label_axes(values: list[float]) -> list[float]:
    x, y, z, qw, qx, qy, qz = values
    r20 = 2 * (qx * qz - qw * qy)
    r21, r22 = 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)
    r10, r00 = 2 * (qx * qy + qw * qz), 1 - 2 * (qy * qy + qz * qz)
    rpy = [math.atan2(r21, r22), math.asin(max(-1.0, min(1.0, -r20))), math.atan2(r10, r00)]
    return [x * 1000, y * 1000, z * 1000] + [math.degrees(a) for a in rpy]


def blob_features(image: np.ndarray) -> list[float] | None:
    hsv = cv2.cvtColor(image, cv2.COLOR_BGR2HSV)
    mask = ((hsv[:, :, 0] > 95) & (hsv[:, :, 0] < 130) & (hsv[:, :, 1] > 120)).astype(np.uint8)
    points = cv2.findNonZero(mask)
    if points is None or len(points) < 50:
        return None
    (cx, cy), (w, h), angle = cv2.minAreaRect(points)
    if w < h:  # the long side defines the angle, folded into (-45, 45]
        angle, w = angle - 90, h
    angle = (angle + 45) % 90 - 45
    return [cx, cy, w, angle, 1.0]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dataset", type=Path, help="a `vkservo dataset` directory of connector A1, A2 or A3")
    p.add_argument("--samples", type=int, default=600)
    args = p.parse_args()
    with open(args.dataset / "labels.csv") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))][1 : args.samples + 1]
    features, labels = [], []
    for row in rows:
        found = blob_features(cv2.imread(str(args.dataset / row[0]), cv2.IMREAD_COLOR))
        if found is not None:
            features.append(found)
            labels.append(label_axes([float(v) for v in row[2:9]]))
    if len(features) < 20:
        raise SystemExit(f"{args.dataset}: found the blue connector in only {len(features)} images (is it an A connector?)")
    f, l = np.array(features), np.array(labels)
    print(f"{len(f)} images of {args.dataset}; least squares on the connector's centre, length and angle")
    print(f"{'axis':<10} {'spread (std)':>12} {'unexplained':>12} {'explained':>10}")
    for k, name in enumerate(AXES):
        coefficients, *_ = np.linalg.lstsq(f, l[:, k], rcond=None)
        residual = (l[:, k] - f @ coefficients).std()
        print(f"{name:<10} {l[:, k].std():12.2f} {residual:12.2f} {100 * (1 - residual ** 2 / l[:, k].var()):9.0f}%")


if __name__ == "__main__":
    main()
