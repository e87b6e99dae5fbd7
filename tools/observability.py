#!/usr/bin/python3
"""What the simulator's images say about each pose axis: why x and y are the hard ones.

    /usr/bin/python3 tools/observability.py [--dataset build/data1k/A1] [--samples 600] [--input-width 227]

1. Geometry (always): the pose that looks most like a 1 mm sideways move without moving
   sideways (least squares over y, z, roll, pitch, yaw on a grid of plane points across the
   view; camera as servo/sim/camera_model.hpp: 640x480, 70 deg, 30 mm beside the tool,
   15 cm up), and how far apart the two images still are, in pixels of the network input;
   and how far apart the camera's own light puts its highlight in the two.
2. A dataset of a blue (A) connector (--dataset): for every image, of a blue (A) connector, segments the connector body,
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

FOCAL_PX = 320 / math.tan(math.radians(35))  # 640 px wide, 70 deg
CAMERA_BESIDE_M, HEIGHT_M = 0.030, 0.15


def _rotation(axis: int, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


def _transform(r: np.ndarray, t) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = r, t
    return m


def world_from_camera(pose: np.ndarray) -> np.ndarray:
    """The camera in the world for T_d2e = (x, y, z m, roll, pitch, yaw rad)."""
    world_from_default = _transform(_rotation(0, math.pi), [0, 0, HEIGHT_M])
    d2e = _transform(_rotation(2, pose[5]) @ _rotation(1, pose[4]) @ _rotation(0, pose[3]), pose[:3])
    return world_from_default @ d2e @ _transform(np.eye(3), [CAMERA_BESIDE_M, 0, 0])


def project(pose: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Pixels (640x480 image) of world points (4 x N, homogeneous) seen from pose."""
    c = (np.linalg.inv(world_from_camera(pose)) @ points)[:3]
    return np.stack([FOCAL_PX * c[0] / c[2] + 319.5, FOCAL_PX * c[1] / c[2] + 239.5], axis=1)


def project_plane_grid(pose: np.ndarray) -> np.ndarray:
    """Pixels of a grid of plane points."""
    grid = np.array([[x, y, 0, 1] for x in np.linspace(-0.07, 0.13, 21) for y in np.linspace(-0.07, 0.07, 15)]).T
    return project(pose, grid)


def camera_foot(pose: np.ndarray) -> np.ndarray:
    """Pixel of the camera's foot on the plane: where the light it carries peaks (--ring-light, --gloss)."""
    centre = world_from_camera(pose)[:3, 3]
    return project(pose, np.array([[centre[0]], [centre[1]], [0.0], [1.0]]))[0]


def sideways_lookalike(input_width: int) -> None:
    moved = np.array([0.001, 0, 0, 0, 0, 0.0])
    target = project_plane_grid(moved)
    partner, free = np.zeros(6), [1, 2, 3, 4, 5]  # x stays 0: everything but the sideways move
    for _ in range(30):  # Gauss-Newton with numeric derivatives
        residual = (project_plane_grid(partner) - target).ravel()
        jacobian = []
        for k in free:
            step = np.zeros(6)
            step[k] = 1e-6
            jacobian.append(((project_plane_grid(partner + step) - target).ravel() - residual) / 1e-6)
        partner[free] -= np.linalg.lstsq(np.array(jacobian).T, residual, rcond=None)[0]
    scale = input_width / 640
    apart = np.linalg.norm(project_plane_grid(partner) - target, axis=1) * scale
    shift = np.linalg.norm(target - project_plane_grid(np.zeros(6)), axis=1).mean() * scale
    print(f"a 1 mm sideways move (x) shifts the image {shift:.2f} px at {input_width} px wide; the pose most like it "
          f"without moving sideways is pitch {math.degrees(partner[4]):.2f} deg, z {partner[2] * 1000:.2f} mm;")
    print(f"  their images differ by at most {apart.max():.2f} px (rms {math.sqrt((apart ** 2).mean()):.2f} px): "
          f"x must be read from that, the tilt of the plane in perspective")
    foot = np.linalg.norm(camera_foot(partner) - camera_foot(moved)) * scale
    print(f"  lit from the camera (--ring-light, --gloss), the highlight at the camera's foot lies {foot:.2f} px apart "
          f"in the two images: the light separates them")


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
    p.add_argument("--dataset", type=Path, help="a `vkservo dataset` directory of connector A1, A2 or A3")
    p.add_argument("--samples", type=int, default=600)
    p.add_argument("--input-width", type=int, default=227,
                   help="the network's input width (the image is resized to it)")
    args = p.parse_args()
    sideways_lookalike(args.input_width)
    if not args.dataset:
        return
    with open(args.dataset / "labels.csv") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))][1:args.samples + 1]
    features, labels = [], []
    for row in rows:
        found = blob_features(cv2.imread(str(args.dataset / row[0]), cv2.IMREAD_COLOR))
        if found is not None:
            features.append(found)
            labels.append(label_axes([float(v) for v in row[2:9]]))
    if len(features) < 20:
        raise SystemExit(f"{args.dataset}: found the blue connector in only {len(features)} images "
                         "(is it an A connector?)")
    f, truth = np.array(features), np.array(labels)
    print(f"{len(f)} images of {args.dataset}; least squares on the connector's centre, length and angle")
    print(f"{'axis':<10} {'spread (std)':>12} {'unexplained':>12} {'explained':>10}")
    for k, name in enumerate(AXES):
        coefficients, *_ = np.linalg.lstsq(f, truth[:, k], rcond=None)
        residual = (truth[:, k] - f @ coefficients).std()
        explained = 100 * (1 - residual ** 2 / truth[:, k].var())
        print(f"{name:<10} {truth[:, k].std():12.2f} {residual:12.2f} {explained:9.0f}%")


if __name__ == "__main__":
    main()
