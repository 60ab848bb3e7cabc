"""Definitions of the test cameras (written to cameras/*.yaml by make_set.py)."""
import math
import os

import numpy as np

import vslib


def _hfov_deg(fx, cx, cy, w, D):
    xl, yl = vslib.undistort_norm(np.array([(-0.5 - cx) / fx]), np.array([0.0]), D)
    xr, yr = vslib.undistort_norm(np.array([(w - 0.5 - cx) / fx]), np.array([0.0]), D)
    return math.degrees(math.atan(-xl[0]) + math.atan(xr[0]))


def _fx_for_hfov(hfov, w, cx, cy, D):
    lo, hi = 50.0, 5000.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _hfov_deg(mid, cx, cy, w, D) > hfov:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def write_all(outdir, repo):
    os.makedirs(outdir, exist_ok=True)
    src = vslib.Camera(os.path.join(repo, "cameras", "default_384x288.yaml"))
    vslib.write_camera(os.path.join(outdir, "pal_384x288.yaml"), src.w, src.h, src.K, src.D,
                       "Flight camera: the values of cameras/default_384x288.yaml (384 x 288, 45 deg, mild distortion).")
    # HD: 60 deg horizontal (pinhole), principal point a few pixels off centre
    D = np.array([-0.05, 0.012, 0.0003, -0.0002, 0.0])
    fx = 640.0 / math.tan(math.radians(30.0))
    K = np.array([[fx, 0, 639.5 + 4.3], [0, fx, 359.5 - 3.1], [0, 0, 1.0]])
    vslib.write_camera(os.path.join(outdir, "hd_1280x720.yaml"), 1280, 720, K, D,
                       "HD camera: 1280 x 720, 60 deg horizontal, principal point off centre, small distortion.")
    # wide-angle board camera: 105 deg horizontal (edge rays through the principal row)
    D = np.array([-0.30, 0.08, 0.0006, -0.0004, 0.0])
    cx, cy = 319.5 + 7.0, 239.5 - 5.0
    fx = _fx_for_hfov(105.0, 640, cx, cy, D)
    K = np.array([[fx, 0, cx], [0, fx * 1.002, cy], [0, 0, 1.0]])
    vslib.write_camera(os.path.join(outdir, "wide_640x480.yaml"), 640, 480, K, D,
                       "Wide-angle board camera: 640 x 480, 105 deg horizontal, strong barrel distortion.")
    # tele: 640 x 480, 22 deg horizontal, slight pincushion
    D = np.array([0.04, 0.0, -0.0002, 0.0003, 0.0])
    fx = 320.0 / math.tan(math.radians(11.0))
    K = np.array([[fx, 0, 319.5 - 2.5], [0, fx, 239.5 + 3.5], [0, 0, 1.0]])
    vslib.write_camera(os.path.join(outdir, "tele_640x480.yaml"), 640, 480, K, D,
                       "Tele camera: 640 x 480, 22 deg horizontal, slight pincushion distortion.")
