"""The vkservo Python module: parity with the C++ estimator (through `vkservo track`, which
runs vkservo::Estimator), its options, its pose object, its errors and the GIL.

Run by ctest (python.pytest) with PYTHONPATH at the built module and VKSERVO_CLI at the
built command-line tool; models are the shipped ones, found by name."""
import json
import os
import shutil
import subprocess
import threading

import cv2
import numpy as np
import pytest

import vkservo

FIXTURES = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "fixtures")
REFERENCE = cv2.imread(os.path.join(FIXTURES, "scene_ref.png"))
CURRENT = cv2.imread(os.path.join(FIXTURES, "scene_cur.png"))


@pytest.fixture(scope="module")
def estimator():
    return vkservo.Estimator("paper-w025.onnx")


def cpp_estimate(tmp_path, one_order=False):
    """The C++ estimator's answer for (REFERENCE, CURRENT), as `vkservo track` prints it."""
    frames = tmp_path / "frames"
    frames.mkdir()
    shutil.copy(os.path.join(FIXTURES, "scene_cur.png"), frames / "0.png")
    command = [os.environ["VKSERVO_CLI"], "track", "--model", "paper-w025.onnx", "--input", str(frames),
               "--reference", os.path.join(FIXTURES, "scene_ref.png")] + (["--one-order"] if one_order else [])
    lines = subprocess.run(command, check=True, capture_output=True, text=True).stdout.splitlines()
    assert len(lines) == 1
    return json.loads(lines[0])["delta"]


@pytest.mark.parametrize("one_order", [False, True])
def test_matches_the_cpp_estimator(tmp_path, one_order):
    est = vkservo.Estimator("paper-w025.onnx", both_orders=not one_order)
    est.set_reference(REFERENCE)
    pose = est.estimate(CURRENT)
    want = cpp_estimate(tmp_path, one_order)
    # track prints 4 decimals; the same code on the same device otherwise.
    np.testing.assert_allclose(pose.translation_mm, want["translation_mm"], atol=1e-3)
    np.testing.assert_allclose(pose.quaternion_wxyz, want["quaternion_wxyz"], atol=1e-4)
    np.testing.assert_allclose(pose.roll_pitch_yaw_deg, want["roll_pitch_yaw_deg"], atol=1e-3)
    # A real estimate, not the identity: the fixture pair is millimetres apart.
    assert np.linalg.norm(pose.translation_mm) > 0.5


def test_rgb_input_and_grey_input(estimator):
    estimator.set_reference(REFERENCE)
    bgr = estimator.estimate(CURRENT)
    rgb_estimator = vkservo.Estimator("paper-w025.onnx", color="rgb")
    rgb_estimator.set_reference(np.ascontiguousarray(REFERENCE[:, :, ::-1]))
    rgb = rgb_estimator.estimate(CURRENT[:, :, ::-1])  # a strided view is fine too
    np.testing.assert_allclose(rgb.matrix, bgr.matrix, atol=1e-9)
    # Grey images run (the model sees the grey value in every channel) and differ.
    grey = estimator.estimate(cv2.cvtColor(CURRENT, cv2.COLOR_BGR2GRAY))
    assert not np.allclose(grey.matrix, bgr.matrix)


def test_pose_object_is_consistent(estimator):
    pose = estimator.estimate_pair(REFERENCE, CURRENT)
    m = pose.matrix
    assert m.shape == (4, 4)
    np.testing.assert_allclose(m[:3, :3] @ m[:3, :3].T, np.eye(3), atol=1e-9)
    np.testing.assert_allclose(m[:3, 3] * 1000, pose.translation_mm, atol=1e-9)
    np.testing.assert_allclose(pose.translation_m * 1000, pose.translation_mm, atol=1e-12)
    w, x, y, z = pose.quaternion_wxyz
    from_quaternion = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
    np.testing.assert_allclose(from_quaternion, m[:3, :3], atol=1e-9)
    assert pose.convention == "paper" and pose.stage == "coarse"
    # Paper convention: the target is delta x current.
    current = np.eye(4)
    current[:3, 3] = [0.001, -0.002, 0.003]
    np.testing.assert_allclose(pose.target(current), m @ current, atol=1e-12)
    assert 0 < pose.device_ms <= pose.total_ms
    assert pose.preprocess_ms > 0


def test_info_and_devices(estimator):
    info = estimator.info
    assert info["architecture"] == "paper" and info["input"] == (3, 227, 227)
    assert info["stages"] == ["coarse"] and info["color"] == "bgr"
    names = [d["name"] for d in vkservo.devices()]
    assert info["device"] in names


def test_fp16_weights_estimate_near_fp32(estimator):
    # Holding the weights as fp16 moves the shipped model's estimates by ~0.02 mm / deg
    # (docs/benchmarks.md, "fp16 weights"); a misread weight moves them by millimetres.
    half = vkservo.Estimator("paper-w025.onnx", precision="fp16-weights")
    assert half.info["precision"] == "fp16-weights" and estimator.info["precision"] == "fp32"
    a = estimator.estimate_pair(REFERENCE, CURRENT)
    b = half.estimate_pair(REFERENCE, CURRENT)
    np.testing.assert_allclose(b.translation_mm, a.translation_mm, atol=0.1)
    assert not np.array_equal(b.translation_mm, a.translation_mm)
    with pytest.raises(vkservo.InputError, match="precision: unknown value 'fp8'"):
        vkservo.Estimator("paper-w025.onnx", precision="fp8")


def test_bad_input_raises_with_the_cpp_message(estimator):
    with pytest.raises(vkservo.InputError, match="want a uint8 array"):
        estimator.estimate(np.zeros((10, 10, 3), np.float32))
    with pytest.raises(ValueError, match="want H x W x 3 .colour. or H x W .grey., got 3 dimensions with 4 channels"):
        estimator.estimate(np.zeros((10, 10, 4), np.uint8))
    with pytest.raises(vkservo.InputError, match="nothing-like-this.onnx: no such file"):
        vkservo.Estimator("nothing-like-this.onnx")
    with pytest.raises(vkservo.InputError, match="set_reference"):
        vkservo.Estimator("paper-w025.onnx").estimate(CURRENT)
    with pytest.raises(vkservo.InputError, match="color must be 'bgr' or 'rgb'"):
        vkservo.Estimator("paper-w025.onnx", color="hsv")
    with pytest.raises(vkservo.InputError, match="4 x 4"):
        estimator.estimate_pair(REFERENCE, CURRENT).target(np.eye(3))
    # A broken model file is a ModelError (a vkservo.Error), naming the file.
    with pytest.raises(vkservo.Error, match="paper_small.golden"):
        vkservo.Estimator(os.path.join(FIXTURES, "paper_small.golden"))


def test_device_work_releases_the_gil(estimator):
    estimator.set_reference(REFERENCE)
    count = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    thread = threading.Thread(target=spin)
    thread.start()
    try:
        before = count[0]
        estimator.estimate(CURRENT)  # tens of milliseconds on the device
        during = count[0] - before
    finally:
        stop.set()
        thread.join()
    # With the GIL held the other thread would not run at all during the call.
    assert during > 1000
