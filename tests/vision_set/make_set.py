#!/usr/bin/python3
"""Regenerates the independent vision test set: cameras/, images/, manifest.json.

    python3 tests/vision_set/make_set.py [--out DIR] [--quick N] [--work DIR]

Every image is drawn from its own seeded generator (SEED, image index), so a
re-run gives the same files; --quick N makes N images spread over the plan.
POV-Ray renders an ideal linear pinhole image (16-bit, anti-aliased, no
jitter) of the scene; Python resamples it into the target camera (exact
OpenCV distortion), then applies the degradations.  See README.md.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vslib            # noqa: E402
import scene            # noqa: E402
import cameras_def      # noqa: E402

SEED = 20261222
HERE = vslib.HERE

# S: pinhole render density (pinhole pixels per target pixel at the point of
# largest magnification), ss: sub-samples per target pixel and axis.
CAMERAS = {
    "pal_384x288": {"S": 2.0, "ss": 3},
    "hd_1280x720": {"S": 1.4, "ss": 3},
    "wide_640x480": {"S": 1.6, "ss": 3},
    "tele_640x480": {"S": 1.6, "ss": 3},
}
POSITIVES = {"pal_384x288": 300, "wide_640x480": 95, "hd_1280x720": 80, "tele_640x480": 35}
NEGATIVES = {"no-pad": 10, "circle-grid": 9, "random-circles": 9, "wrong-codes": 10,
             "mirror": 9, "other-triplets": 9}
# appended after the plan above (new indices; the images before are unchanged)
EXTRA_POSITIVES = {"pal_384x288": 55}
NEG_CAMERAS = ["pal_384x288"] * 6 + ["wide_640x480"] * 2 + ["hd_1280x720", "tele_640x480"]
CAM_CLASS = {"pal_384x288": "pal", "hd_1280x720": "hd", "wide_640x480": "wide-angle",
             "tele_640x480": "tele"}
FOUR_PX_TRIPLET = 4  # index of the largest triplet (used in range sampling)


# ----------------------------------------------------------------------------
def build_plan():
    """Deterministic list of jobs (image index -> camera, positive / kind)."""
    pos = []
    for cam, n in POSITIVES.items():
        for i in range(n):
            job = {"camera": cam, "positive": True}
            if cam == "hd_1280x720" and i % 3 == 0:
                job["long_range"] = True
            pos.append(job)
    neg = []
    c = 0
    for kind, n in NEGATIVES.items():
        for i in range(n):
            neg.append({"camera": NEG_CAMERAS[c % len(NEG_CAMERAS)], "positive": False, "kind": kind})
            c += 1
    # interleave deterministically (positives by camera round robin, a negative every ~9)
    rng = np.random.default_rng([SEED, 999])
    order = rng.permutation(len(pos))
    pos = [pos[i] for i in order]
    jobs = []
    ni = 0
    for i, j in enumerate(pos):
        jobs.append(j)
        if (i + 1) % 8 == 0 and ni < len(neg):
            jobs.append(neg[ni])
            ni += 1
    jobs += neg[ni:]
    for cam, n in EXTRA_POSITIVES.items():
        jobs += [{"camera": cam, "positive": True} for _ in range(n)]
    for i, j in enumerate(jobs):
        j["index"] = i + 1
    return jobs


# ----------------------------------------------------------------------------
def sample_pose(rng, cam, job, pad):
    wide = "wide" in cam.name
    low_el = rng.random() < 0.22
    el = rng.uniform(15, 30) if low_el else rng.uniform(30, 90)
    f = cam.fx
    r4 = pad["triplets"][FOUR_PX_TRIPLET]["disc_radius_m"]
    if job.get("long_range"):
        el = rng.uniform(25, 90) if not low_el else rng.uniform(18, 30)
        rng_m = rng.uniform(20, 30)
    elif rng.random() < 0.85:
        rmax = min(30.0, 0.95 * f * r4 * math.sin(math.radians(el)) / 4.5)
        rmax = max(rmax, 1.5)
        rng_m = rng.uniform(1.0, rmax) if rng.random() < 0.6 else math.exp(rng.uniform(0, math.log(rmax)))
    else:
        rng_m = math.exp(rng.uniform(0, math.log(30)))
    yaw = rng.uniform(0, 360)
    # where the pad centre goes in the image
    p = rng.random()
    modes = (0.2, 0.5, 0.8) if wide else (0.35, 0.7, 0.85)
    w, h = cam.w, cam.h
    if p < modes[0]:
        mode = "centre"
        u, v = rng.uniform(0.3, 0.7) * w, rng.uniform(0.3, 0.7) * h
    elif p < modes[1]:
        mode = "anywhere"
        u, v = rng.uniform(0.05, 0.95) * w, rng.uniform(0.05, 0.95) * h
    elif p < modes[2]:
        mode = "corner"
        fu, fv = rng.uniform(0.03, 0.18), rng.uniform(0.03, 0.18)
        u = fu * w if rng.random() < 0.5 else (1 - fu) * w
        v = fv * h if rng.random() < 0.5 else (1 - fv) * h
    else:
        mode = "edge"
        fe = rng.uniform(-0.04, 0.08)
        side = rng.integers(4)
        if side < 2:
            u = fe * w if side == 0 else (1 - fe) * w
            v = rng.uniform(0.1, 0.9) * h
        else:
            v = fe * h if side == 2 else (1 - fe) * h
            u = rng.uniform(0.1, 0.9) * w
    roll = rng.uniform(-180, 180) if rng.random() < 0.5 else rng.normal(0, 15)
    e, a = math.radians(el), math.radians(yaw)
    C = rng_m * np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])
    R, t = vslib.pose_for_pixel(cam, C, [0, 0, 0], u, v, math.radians(roll))
    return {"R": R, "t": t, "C": C, "range_m": rng_m, "elevation_deg": el, "yaw_deg": yaw,
            "roll_deg": roll, "aim_px": [u, v], "aim_mode": mode}


_RAYS = {}


def grid_rays(cam, step=4):
    key = (cam.name, step)
    if key not in _RAYS:
        uu = np.unique(np.concatenate([np.arange(0, cam.w, step), [cam.w - 1]]))
        vv = np.unique(np.concatenate([np.arange(0, cam.h, step), [cam.h - 1]]))
        U, V = np.meshgrid(uu, vv)
        x, y = vslib.pixel_to_norm(cam, U.ravel(), V.ravel())
        _RAYS[key] = np.stack([x, y, np.ones_like(x)], 1)
    return _RAYS[key]


def sphere_in_view(cam, pose, centre, radius):
    d = grid_rays(cam) @ pose["R"]              # world directions (rows)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    oc = pose["C"] - np.asarray(centre)
    b = d @ oc
    c = oc @ oc - radius * radius
    disc = b * b - c
    hit = (disc > 0) & (-b + np.sqrt(np.maximum(disc, 0)) > 0)
    return bool(hit.any())


def sun_vector(el, az):
    e, a = math.radians(el), math.radians(az)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def sample_scene(rng, cam, pose, job, pad):
    sc = {"objects": [], "boards": []}
    classes = []
    low_sun = rng.random() < 0.18
    sun_el = rng.uniform(10, 25) if low_sun else rng.uniform(28, 72)
    sun_az = rng.uniform(0, 360)
    if low_sun:
        classes.append("low-sun")
    ratio = rng.uniform(0.15, 0.40)
    sd = sun_vector(sun_el, sun_az)
    sc.update(sky=ratio, sun_dir=list(sd), sun_irr=(1 - ratio) / math.sin(math.radians(sun_el)),
              padw=rng.uniform(0.75, 0.85), padb=rng.uniform(0.04, 0.06),
              gseed=list(rng.uniform(-200, 200, 3)))
    g = rng.random()
    sc["ground"] = "grass" if g < 0.4 else ("tarmac" if g < 0.73 else "gravel")
    classes.append(sc["ground"])
    info = {"sun_elevation_deg": sun_el, "sun_azimuth_deg": sun_az, "sky_shadow_ratio": ratio,
            "pad_white_reflectance": sc["padw"], "pad_black_reflectance": sc["padb"]}
    # helicopter shadow
    if rng.random() < 0.17:
        for attempt in range(40):
            hgt = rng.uniform(5, 22)
            p = np.array([rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8), 0.0])
            centre = p + sd * (hgt / sd[2])
            heading = rng.uniform(0, 360)
            # local bounding-sphere centre (-0.3, 0.6, 0) in the heli frame (POV: x fwd, y up)
            hh = math.radians(heading)
            # POV 'rotate y*a' turns x towards -z (left-handed): pad frame (x, y) -> rotate by -a
            off = np.array([-0.3 * math.cos(-hh), -0.3 * math.sin(-hh), 0.6])
            origin = centre - off
            if not sphere_in_view(cam, pose, centre, 2.3):
                sc["objects"].append({"type": "heli", "pos": list(origin), "heading_deg": heading,
                                      "rotor_deg": rng.uniform(0, 180), "grey": rng.uniform(0.08, 0.35)})
                classes.append("shadow-heli")
                info["heli_height_m"] = hgt
                break
    # posts
    if rng.random() < (0.6 if low_sun else 0.2):
        n = 1 + int(rng.random() < 0.35)
        sh = np.array([sd[0], sd[1]]) / math.hypot(sd[0], sd[1])
        placed = 0
        for attempt in range(60):
            if placed >= n:
                break
            p = np.array([rng.uniform(-0.8, 0.8), rng.uniform(-0.8, 0.8)])
            hgt = rng.uniform(1.5, 4.0)
            L = hgt / math.tan(math.radians(sun_el))
            if 0.9 * L < 1.5:
                hgt = 1.7 * math.tan(math.radians(sun_el)) / 0.9
                L = hgt / math.tan(math.radians(sun_el))
            s = rng.uniform(1.3, min(0.9 * L, 7.0))
            base = p + s * sh
            if max(abs(base[0]), abs(base[1])) < 1.3:
                continue
            sc["objects"].append({"type": "post", "x": base[0], "y": base[1], "h": hgt,
                                  "r": rng.uniform(0.04, 0.10), "grey": rng.uniform(0.25, 0.5),
                                  "sign": bool(rng.random() < 0.3), "sign_deg": rng.uniform(0, 180)})
            placed += 1
        if placed:
            classes.append("shadow-post")
    # an object on the pad (partial occlusion)
    if job["positive"] and rng.random() < 0.15:
        k = rng.random()
        x, y = rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7)
        if k < 0.45:
            o = {"type": "skid", "x": x, "y": y, "angle_deg": rng.uniform(0, 180),
                 "length": rng.uniform(1.2, 2.4), "z": rng.uniform(0.03, 0.3), "r": rng.uniform(0.02, 0.04),
                 "single": bool(rng.random() < 0.3), "gap": rng.uniform(0.5, 0.9), "grey": rng.uniform(0.15, 0.5)}
        elif k < 0.8:
            o = {"type": "foot", "x": x, "y": y, "angle_deg": rng.uniform(0, 360), "grey": rng.uniform(0.04, 0.25)}
        else:
            o = {"type": "box", "x": x, "y": y, "sx": rng.uniform(0.25, 0.5), "sy": rng.uniform(0.15, 0.35),
                 "sz": rng.uniform(0.1, 0.3), "angle_deg": rng.uniform(0, 180), "grey": rng.uniform(0.1, 0.6)}
        sc["objects"].append(o)
        classes.append("occluder-" + o["type"])
    return sc, classes, info


# ----------------------------------------------------------------------------
def codes_equivalent(a, b):
    """True if triplet code sequences a, b are the same up to a cyclic turn."""
    return any(list(a) == list(b[i:] + b[:i]) for i in range(3))


def negative_boards(rng, kind, pad):
    """Boards (white rectangles with discs) of a negative, and its parameters."""
    real = [t["codes"] for t in pad["triplets"]]
    half = pad["size_m"] / 2
    if kind == "no-pad":
        return [], {}
    if kind == "wrong-codes":
        m = rng.random()
        if m < 0.3:
            codes = [[0, 0, 0] for _ in real]
            mode = "all-zero"
        elif m < 0.65:
            while True:
                perm = list(rng.permutation(len(real)))
                codes = [list(real[i]) for i in perm]
                if sum(not codes_equivalent(c, r) for c, r in zip(codes, real)) >= 3:
                    break
            mode = "triplets-swapped"
        else:
            codes = []
            for r in real:
                while True:
                    c = [int(v) for v in rng.integers(0, 3, 3)]
                    if sorted(c) != sorted(r):
                        break
                codes.append(c)
            mode = "random-codes"
        return ([{"hx": half, "hy": half, "discs": vslib.pad_discs(pad, codes_override=codes)}],
                {"wrong_codes_mode": mode, "codes": codes})
    if kind == "mirror":
        discs = vslib.pad_discs(pad, mirror=True)
        return [{"hx": half, "hy": half, "discs": discs}], {"mirror": "x -> -x"}
    if kind == "circle-grid":
        asym = rng.random() < 0.5
        hx, hy = rng.uniform(0.5, 1.1), rng.uniform(0.4, 0.9)
        discs = []
        if asym:          # like OpenCV's asymmetric circles grid (4 x 11)
            rows, cols = int(rng.integers(4, 8)), int(rng.integers(3, 6))
            s = min(2 * hx / (2 * cols + 1.5), 2 * hy / (rows + 1.0))
            r = s * rng.uniform(0.25, 0.4)
            for i in range(rows):
                for j in range(cols):
                    x = (2 * j + i % 2 - (2 * cols - 1) / 2) * s
                    y = (i - (rows - 1) / 2) * s
                    discs.append({"k": None, "j": None, "cx": x, "cy": y, "r": r, "r_in": 0})
        else:
            nx, ny = int(rng.integers(4, 10)), int(rng.integers(3, 8))
            s = min(2 * hx / (nx + 0.8), 2 * hy / (ny + 0.8))
            r = s * rng.uniform(0.2, 0.38)
            for i in range(ny):
                for j in range(nx):
                    discs.append({"k": None, "j": None, "cx": (j - (nx - 1) / 2) * s, "cy": (i - (ny - 1) / 2) * s,
                                  "r": r, "r_in": 0})
        return [{"hx": hx, "hy": hy, "discs": discs}], {"grid": "asymmetric" if asym else "regular"}
    if kind == "random-circles":
        n = int(rng.integers(10, 45))
        discs = []
        for _ in range(2000):
            if len(discs) >= n:
                break
            r = math.exp(rng.uniform(math.log(0.015), math.log(0.3)))
            x, y = rng.uniform(-half + r + 0.02, half - r - 0.02), rng.uniform(-half + r + 0.02, half - r - 0.02)
            if all(math.hypot(x - d["cx"], y - d["cy"]) > r + d["r"] + 0.01 for d in discs):
                r_in = r * rng.choice([0.3, 0.55]) if rng.random() < 0.3 else 0
                discs.append({"k": None, "j": None, "cx": x, "cy": y, "r": r, "r_in": r_in})
        return [{"hx": half, "hy": half, "discs": discs}], {"n_circles": len(discs)}
    if kind == "other-triplets":
        nt = int(rng.integers(2, 6))
        discs = []
        trip = []
        r = rng.uniform(0.015, 0.03)
        for k in range(nt):
            ratio = rng.choice([rng.uniform(2.4, 3.4), rng.uniform(4.8, 7.0)])   # the pad uses side = 4 r
            side = ratio * r
            rot = rng.uniform(0, 120)
            Rc = side / math.sqrt(3)
            if Rc + r > half * 0.95:
                break
            codes = [int(v) for v in rng.integers(0, 3, 3)]
            for j in range(3):
                phi = math.radians(90 + 120 * j + rot)
                discs.append({"k": None, "j": None, "cx": Rc * math.cos(phi), "cy": Rc * math.sin(phi), "r": r,
                              "r_in": [0, 0.3, 0.55][codes[j]] * r})
            trip.append({"radius_m": r, "side_over_radius": ratio, "rotation_deg": rot, "codes": codes})
            r *= rng.uniform(1.7, 2.3)
        # drop discs that overlap
        keep = []
        for d in discs:
            if all(math.hypot(d["cx"] - e["cx"], d["cy"] - e["cy"]) > d["r"] + e["r"] + 0.005 for e in keep):
                keep.append(d)
        return [{"hx": half, "hy": half, "discs": keep}], {"triplets": trip}
    raise ValueError(kind)


def negative_clutter(rng, sc):
    if sc["ground"] == "tarmac" and rng.random() < 0.6:
        for _ in range(int(rng.integers(1, 3))):
            sc["objects"].append({"type": "stripe", "x": rng.uniform(-2, 2), "y": rng.uniform(-2, 2),
                                  "length": rng.uniform(2, 6), "width": rng.uniform(0.1, 0.3),
                                  "angle_deg": rng.uniform(0, 180), "grey": rng.uniform(0.5, 0.75)})
    if rng.random() < 0.4:
        sc["objects"].append({"type": "manhole", "x": rng.uniform(-1.5, 1.5), "y": rng.uniform(-1.5, 1.5),
                              "r": rng.uniform(0.3, 0.5)})
    if rng.random() < 0.3:
        sc["objects"].append({"type": "box", "x": rng.uniform(-1.5, 1.5), "y": rng.uniform(-1.5, 1.5),
                              "sx": rng.uniform(0.3, 0.8), "sy": rng.uniform(0.3, 0.6), "sz": rng.uniform(0.2, 0.5),
                              "angle_deg": rng.uniform(0, 180), "grey": rng.uniform(0.5, 0.8), "on_pad": False})


# ----------------------------------------------------------------------------
def sample_degradation(rng, cam):
    d = {}
    d["noisy"] = bool(rng.random() < 0.55)
    if d["noisy"]:
        d["read_noise_sigma_dn"] = math.exp(rng.uniform(0, math.log(6)))
        d["shot_noise_gain_dn_per_electron"] = math.exp(rng.uniform(math.log(0.02), math.log(0.2)))
    d["gamma"] = 2.2 if rng.random() < 0.45 else 1.0
    e = rng.random()
    d["exposure"] = "over" if e < 0.12 else ("under" if e < 0.24 else "normal")
    if d["exposure"] == "normal":
        d["pad_white_out_dn"] = rng.uniform(170, 235)
    elif d["exposure"] == "under":
        d["pad_white_out_dn"] = rng.uniform(40, 70)
    else:
        d["pad_white_linear_over_full_scale"] = rng.uniform(1.3, 2.2)
        d["veil_dn"] = rng.uniform(0.04, 0.12) * 255
    if rng.random() < 0.2:
        if "wide" in cam.name or rng.random() < 0.5:
            d["vignetting"] = {"type": "radial", "corner_factor": rng.uniform(0.5, 0.7)}
        else:
            d["vignetting"] = {"type": "cos4"}
    b = rng.random()
    if b < 0.15:
        if rng.random() < 0.6:
            d["defocus"] = {"type": "disc", "radius_px": rng.uniform(1, 3)}
        else:
            d["defocus"] = {"type": "gaussian", "sigma_px": rng.uniform(1, 2)}
    elif b < 0.28:
        d["motion_blur"] = {"length_px": rng.uniform(2, 8), "angle_deg": rng.uniform(0, 180)}
    # JPEG share: 20 % on the small cameras; on the large ones (size budget)
    # most noisy images and a good part of the others
    pj = 0.2
    if cam.name == "hd_1280x720":
        pj = 1.0 if d["noisy"] else 0.4
    elif cam.name == "wide_640x480":
        pj = 0.65 if d["noisy"] else 0.35
    jq = int(rng.integers(50, 91))
    if rng.random() < pj:
        d["jpeg_quality"] = jq
    return d


def disc_kernel(radius, ss=8):
    n = int(math.ceil(radius)) + 1
    c = (np.arange((2 * n + 1) * ss) + 0.5) / ss - (n + 0.5)
    X, Y = np.meshgrid(c, c)
    m = (X * X + Y * Y <= radius * radius).astype(np.float64)
    k = m.reshape(2 * n + 1, ss, 2 * n + 1, ss).mean(axis=(1, 3))
    return k / k.sum()


def motion_kernel(length, angle_deg, ss=16):
    n = int(math.ceil(length / 2)) + 2
    k = np.zeros((2 * n + 1, 2 * n + 1))
    a = math.radians(angle_deg)
    ts = np.linspace(-length / 2, length / 2, int(length * ss) + 1)
    for t_ in ts:
        x, y = n + t_ * math.cos(a), n + t_ * math.sin(a)
        x0, y0 = int(math.floor(x)), int(math.floor(y))
        fx, fy = x - x0, y - y0
        k[y0, x0] += (1 - fx) * (1 - fy)
        k[y0, x0 + 1] += fx * (1 - fy)
        k[y0 + 1, x0] += (1 - fx) * fy
        k[y0 + 1, x0 + 1] += fx * fy
    return k / k.sum()


def degrade(lin, d, cam, padw, rng):
    """linear radiance (pad lit white = padw) -> 8-bit grey image."""
    g = d["gamma"]
    if d["exposure"] == "over":
        white_dn = 255.0 * d["pad_white_linear_over_full_scale"]
    else:
        white_dn = 255.0 * (d["pad_white_out_dn"] / 255.0) ** g
    img = lin * (white_dn / padw)
    if "vignetting" in d:
        v = d["vignetting"]
        vv, uu = np.mgrid[0:cam.h, 0:cam.w].astype(np.float64)
        if v["type"] == "cos4":
            x, y = vslib.pixel_to_norm(cam, uu, vv)
            fac = 1.0 / (1.0 + x * x + y * y) ** 2
        else:
            rr = np.hypot(uu - cam.cx, vv - cam.cy)
            rc = max(math.hypot(px - cam.cx, py - cam.cy) for px in (0, cam.w - 1) for py in (0, cam.h - 1))
            fac = 1.0 - (1.0 - v["corner_factor"]) * (rr / rc) ** 2
        img = img * fac
    if "defocus" in d:
        f = d["defocus"]
        if f["type"] == "disc":
            img = cv2.filter2D(img, -1, disc_kernel(f["radius_px"]), borderType=cv2.BORDER_REFLECT)
        else:
            img = cv2.GaussianBlur(img, (0, 0), f["sigma_px"], borderType=cv2.BORDER_REFLECT)
    if "motion_blur" in d:
        m = d["motion_blur"]
        img = cv2.filter2D(img, -1, motion_kernel(m["length_px"], m["angle_deg"]), borderType=cv2.BORDER_REFLECT)
    if "veil_dn" in d:
        img = img + d["veil_dn"]
    if d["noisy"]:
        var = d["shot_noise_gain_dn_per_electron"] * np.maximum(img, 0) + d["read_noise_sigma_dn"] ** 2
        img = img + rng.standard_normal(img.shape) * np.sqrt(var)
    img = np.clip(img, 0, 255)
    if g != 1.0:
        img = 255.0 * (img / 255.0) ** (1.0 / g)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)


def deg_classes(d):
    c = ["noisy" if d["noisy"] else "noise-free", "gamma" if d["gamma"] != 1.0 else "linear"]
    if d["exposure"] == "over":
        c.append("over-exposed")
    elif d["exposure"] == "under":
        c.append("under-exposed")
    if "vignetting" in d:
        c.append("vignetting")
    if "defocus" in d:
        c.append("defocus")
    if "motion_blur" in d:
        c.append("motion-blur")
    if "jpeg_quality" in d:
        c.append("jpeg")
    return c


# ----------------------------------------------------------------------------
_PIXRAYS = {}


def triplet_stats(cam, pose, ids, discs, pad):
    R, t, C = pose["R"], pose["t"], pose["C"]
    rvec, _ = cv2.Rodrigues(R)
    if cam.name not in _PIXRAYS:
        _PIXRAYS[cam.name] = vslib.pixel_rays(cam)
    dw = _PIXRAYS[cam.name] @ R              # world directions of the pixel rays
    with np.errstate(divide="ignore", invalid="ignore"):
        s = -C[2] / dw[..., 2]
    valid = (dw[..., 2] < 0)
    X = C[0] + s * dw[..., 0]
    Y = C[1] + s * dw[..., 1]
    occ = np.isin(ids, scene.OCCLUDER_IDS)
    th = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    out = []
    per_disc = []
    for d in discs:
        P = np.stack([d["cx"] + d["r"] * np.cos(th), d["cy"] + d["r"] * np.sin(th), 0 * th], 1)
        Pc = P @ R.T + t
        uv, _ = cv2.projectPoints(P, rvec, t, cam.K, cam.D)
        uv = uv.reshape(-1, 2)
        front = bool(np.all(Pc[:, 2] > 1e-3))
        inside = front and bool(np.all((uv[:, 0] >= 0) & (uv[:, 0] <= cam.w - 1) & (uv[:, 1] >= 0) & (uv[:, 1] <= cam.h - 1)))
        if front:
            area = 0.5 * abs(np.dot(uv[:, 0], np.roll(uv[:, 1], -1)) - np.dot(uv[:, 1], np.roll(uv[:, 0], -1)))
            semi_minor = float(min(cv2.fitEllipse(uv.astype(np.float32))[1]) / 2)
        else:
            area, semi_minor = float("nan"), float("nan")
        mask = valid & ((X - d["cx"]) ** 2 + (Y - d["cy"]) ** 2 <= d["r"] ** 2)
        n_occ = int((mask & occ).sum())
        n_vis = int((ids == scene.disc_id(d["k"], d["j"])).sum())
        per_disc.append({"inside": inside, "area": area, "semi_minor": semi_minor, "occluded_px": n_occ,
                         "visible_px": n_vis, "analytic_px": int(mask.sum())})
    for k in range(len(pad["triplets"])):
        ds = per_disc[3 * k:3 * k + 3]
        in_view = all(q["inside"] and q["occluded_px"] == 0 and q["visible_px"] > 0 for q in ds)
        areas = [q["area"] for q in ds]
        if any(not np.isfinite(a) for a in areas):
            vf = 0.0
        else:
            vf = float(sum(min(q["visible_px"], q["area"]) for q in ds) / max(sum(areas), 1e-9))
        out.append({"k": k, "in_view": bool(in_view),
                    # 0 when a disc is (partly) behind the camera
                    "min_radius_px": round(float(min(q["semi_minor"] for q in ds)), 3) if all(np.isfinite(q["semi_minor"]) for q in ds) else 0.0,
                    "visible_fraction": round(min(vf, 1.0), 4),
                    "occluded_px": int(sum(q["occluded_px"] for q in ds)),
                    "entirely_inside_image": bool(all(q["inside"] for q in ds))})
    return out


def square_inside(cam, pose, half):
    rvec, _ = cv2.Rodrigues(pose["R"])
    s = np.linspace(-half, half, 200)
    P = np.concatenate([np.stack([s, -half + 0 * s], 1), np.stack([half + 0 * s, s], 1),
                        np.stack([s, half + 0 * s], 1), np.stack([-half + 0 * s, s], 1)])
    P = np.concatenate([P, np.zeros((len(P), 1))], 1)
    Pc = P @ pose["R"].T + pose["t"]
    if np.any(Pc[:, 2] <= 1e-3):
        return False
    uv, _ = cv2.projectPoints(P, rvec, pose["t"], cam.K, cam.D)
    uv = uv.reshape(-1, 2)
    return bool(np.all((uv[:, 0] >= 0) & (uv[:, 0] <= cam.w - 1) & (uv[:, 1] >= 0) & (uv[:, 1] <= cam.h - 1)))


# ----------------------------------------------------------------------------
def make_image(job, cams, plans, idplans, pad, out_dir, work, manifest_only=False):
    rng = np.random.default_rng([SEED, job["index"]])
    cam = cams[job["camera"]]
    pose = sample_pose(rng, cam, job, pad)
    sc, classes, info = sample_scene(rng, cam, pose, job, pad)
    extra = {}
    if job["positive"]:
        discs = vslib.pad_discs(pad)
        sc["boards"] = [{"hx": pad["size_m"] / 2, "hy": pad["size_m"] / 2, "discs": discs}]
    else:
        sc["boards"], extra = negative_boards(rng, job["kind"], pad)
        if job["kind"] == "no-pad":
            negative_clutter(rng, sc)
    deg = sample_degradation(rng, cam)
    plan = plans[cam.name]
    base = os.path.join(work, "%04d" % job["index"])
    ext = ".jpg" if "jpeg_quality" in deg else ".png"
    rel = "images/%04d%s" % (job["index"], ext)
    path = os.path.join(out_dir, rel)
    t_render = 0.0
    if manifest_only:      # the image exists already: only its manifest entry
        if not os.path.exists(path):
            raise FileNotFoundError(path)
    else:
        t_render = vslib.povray(scene.scene_text(sc, plan.pov_camera(pose["R"], pose["C"])), base + ".png",
                                plan.W, plan.H, work)
        lin = plan.resample(vslib.read_linear_grey(base + ".png"))
        img = degrade(lin, deg, cam, sc["padw"], rng)
    if manifest_only:
        pass
    elif ext == ".jpg":
        ok, buf = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, deg["jpeg_quality"]])
        open(path, "wb").write(buf.tobytes())
    else:
        cv2.imwrite(path, img, [cv2.IMWRITE_PNG_COMPRESSION, 9])
    rvec, _ = cv2.Rodrigues(pose["R"])
    e = {"file": rel, "camera": "cameras/%s.yaml" % cam.name, "positive": job["positive"]}
    if job["positive"]:
        e["rvec"] = [float(v) for v in rvec.ravel()]
        e["tvec"] = [float(v) for v in pose["t"]]
    else:
        e["negative_kind"] = job["kind"]
        if sc["boards"]:
            e["pattern_rvec"] = [float(v) for v in rvec.ravel()]
            e["pattern_tvec"] = [float(v) for v in pose["t"]]
        e.update(extra)
    e["camera_position_m"] = [float(v) for v in pose["C"]]
    e["range_m"] = round(pose["range_m"], 4)
    e["elevation_deg"] = round(pose["elevation_deg"], 3)
    e["yaw_deg"] = round(pose["yaw_deg"], 3)
    e["roll_deg"] = round(float(pose["roll_deg"]), 3)
    e["aim_px"] = [round(float(v), 2) for v in pose["aim_px"]]
    e["aim_mode"] = pose["aim_mode"]
    classes = list(classes) + deg_classes(deg) + [CAM_CLASS[cam.name]]
    if pose["range_m"] >= 20:
        classes.append("long-range")
    if pose["elevation_deg"] < 30:
        classes.append("low-elevation")
    t_id = 0.0
    if job["positive"]:
        ip = idplans[cam.name]
        t_id = vslib.povray(scene.scene_text(sc, ip.pov_camera(pose["R"], pose["C"]), idpass=True),
                            base + "_id.png", ip.W, ip.H, work, aa=False, bits=8)
        ids = ip.nearest(vslib.read_ids(base + "_id.png"))
        trip = triplet_stats(cam, pose, ids, vslib.pad_discs(pad), pad)
        e["triplets"] = trip
        e["heli_pixels_in_view"] = int((ids == scene.ID_HELI).sum())
        if any(t_["occluded_px"] > 0 for t_ in trip):
            classes.append("occluded")
        if not square_inside(cam, pose, pad["size_m"] / 2):
            classes.append("border-cut")
        if not all(t_["entirely_inside_image"] for t_ in trip):
            classes.append("pattern-cut")
        if not any(t_["in_view"] and (t_["min_radius_px"] or 0) >= 4 for t_ in trip):
            classes.append("no-whole-triplet-4px")
        if e["heli_pixels_in_view"] > 0:
            classes.append("heli-in-view")
    else:
        classes.append(job["kind"])
        if job["kind"] != "no-pad":
            classes.append("pattern")
    e["classes"] = classes
    deg_out = {k: (round(v, 4) if isinstance(v, float) else v) for k, v in deg.items()}
    e["degradation"] = deg_out
    e["scene"] = {k: (round(v, 4) if isinstance(v, float) else v) for k, v in info.items()}
    e["scene"]["ground"] = sc["ground"]
    e["scene"]["objects"] = [{k: (round(v, 4) if isinstance(v, float) else
                                  ([round(x, 4) for x in v] if isinstance(v, list) else v))
                              for k, v in o.items()} for o in sc["objects"]]
    e["render_s"] = round(t_render + t_id, 2)
    for f in ((base + ".png", base + "_id.png", base + ".pov", base + "_id.pov") if not os.environ.get("KEEP_WORK") else ()):
        if os.path.exists(f):
            os.remove(f)
    return e


def du_bytes(path):
    r = subprocess.run(["du", "-sb", path], stdout=subprocess.PIPE)
    return int(r.stdout.split()[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=HERE, help="output folder (default: this folder)")
    ap.add_argument("--quick", type=int, default=0, help="make only N images spread over the plan")
    ap.add_argument("--work", default="/tmp/vision_set_work", help="scratch folder for POV-Ray files")
    ap.add_argument("--only", type=str, default="", help="comma-separated image indices (debugging)")
    ap.add_argument("--manifest-only", action="store_true",
                    help="rebuild manifest.json for the images present in --out (no main render)")
    ap.add_argument("--resume", action="store_true",
                    help="keep the images present in --out (their entries are rebuilt or taken from "
                         "WORK/entries), make the missing ones")
    ap.add_argument("--assemble", action="store_true",
                    help="only write manifest.json from the entries cached in WORK/entries")
    args = ap.parse_args()
    out = os.path.abspath(args.out)
    os.makedirs(os.path.join(out, "images"), exist_ok=True)
    os.makedirs(args.work, exist_ok=True)
    cam_dir = os.path.join(out, "cameras")
    cameras_def.write_all(cam_dir, vslib.REPO)
    pad = vslib.load_pad()
    cams = {n: vslib.Camera(os.path.join(cam_dir, n + ".yaml")) for n in CAMERAS}
    plans = {n: vslib.Plan(cams[n], CAMERAS[n]["S"], CAMERAS[n]["ss"]) for n in CAMERAS}
    idplans = {n: vslib.Plan(cams[n], 1.0, 1) for n in CAMERAS}
    jobs = build_plan()
    if args.quick:
        step = max(1, len(jobs) // args.quick)
        jobs = jobs[::step][:args.quick]
    if args.only:
        keep = set(int(v) for v in args.only.split(","))
        jobs = [j for j in jobs if j["index"] in keep]
    elif args.resume or args.assemble:
        pass
    elif args.manifest_only:
        have = set(int(f[:4]) for f in os.listdir(os.path.join(out, "images")))
        jobs = [j for j in jobs if j["index"] in have]
    else:
        # a full or quick run rewrites the image folder
        for f in os.listdir(os.path.join(out, "images")):
            os.remove(os.path.join(out, "images", f))
    t0 = time.time()
    entries = []
    cache = os.path.join(args.work, "entries")
    os.makedirs(cache, exist_ok=True)
    if args.assemble:
        jobs = [j for j in jobs if os.path.exists(os.path.join(cache, "%04d.json" % j["index"]))]
    if args.resume:
        # the cached ones first, then the cheap cameras (the order of making does
        # not change any image: each has its own generator)
        cost = {"pal_384x288": 0, "tele_640x480": 1, "wide_640x480": 2, "hd_1280x720": 2}
        jobs = sorted(jobs, key=lambda j: (0 if os.path.exists(os.path.join(cache, "%04d.json" % j["index"])) else
                                           1 + cost[j["camera"]], j["index"]))
    for n, job in enumerate(jobs):
        cf = os.path.join(cache, "%04d.json" % job["index"])
        have = [f for f in (os.path.join(out, "images", "%04d%s" % (job["index"], x)) for x in (".png", ".jpg"))
                if os.path.exists(f)]
        if (args.resume or args.assemble) and os.path.exists(cf) and (have or args.assemble):
            e = json.load(open(cf))
        else:
            e = make_image(job, cams, plans, idplans, pad, out, args.work,
                           manifest_only=args.manifest_only or (args.resume and bool(have)))
            if args.resume and have and "render_s_full" not in e:
                e["render_s"] = None          # rendered by an earlier, interrupted run
            with open(cf, "w") as f:
                json.dump(e, f)
        entries.append(e)
        if n % 10 == 0 or n == len(jobs) - 1:
            print("[%d/%d] %s %s %.1fs (elapsed %.0fs)" % (n + 1, len(jobs), e["file"], e["camera"],
                                                         e["render_s"] or 0, time.time() - t0), flush=True)
    wall = time.time() - t0
    entries.sort(key=lambda e: e["file"])
    summary = {"images": len(entries), "positives": sum(e["positive"] for e in entries),
               "negatives": sum(not e["positive"] for e in entries), "classes": {}, "cameras": {}}
    for e in entries:
        for c in e["classes"]:
            summary["classes"][c] = summary["classes"].get(c, 0) + 1
        summary["cameras"][e["camera"]] = summary["cameras"].get(e["camera"], 0) + 1
    summary["classes"] = dict(sorted(summary["classes"].items()))
    summary["whole_triplet_4px"] = sum(1 for e in entries if e["positive"] and any(
        t_["in_view"] and (t_["min_radius_px"] or 0) >= 4 for t_ in e["triplets"]))
    summary["triplets_in_view"] = [sum(1 for e in entries if e["positive"] and e["triplets"][k]["in_view"])
                                   for k in range(len(pad["triplets"]))]
    summary["render_time_povray_s"] = round(sum(e["render_s"] or 0 for e in entries), 1)
    summary["wall_time_s"] = round(wall, 1)
    summary["seed"] = SEED
    summary["render_settings"] = {n: {"S": CAMERAS[n]["S"], "ss": CAMERAS[n]["ss"], "pinhole_px": [plans[n].W, plans[n].H],
                                      "pinhole_f_px": round(plans[n].f, 3)} for n in CAMERAS}
    summary["povray_aa"] = vslib.AA_OPTS
    man = {"description": "Independent ray-traced (POV-Ray) test set for the witas5 landing-pad detector; see README.md",
           "pad": os.path.relpath(vslib.PAD_XML, out), "summary": summary, "images": entries}
    with open(os.path.join(out, "manifest.json"), "w") as f:
        json.dump(man, f, indent=1)
    summary["size_bytes"] = du_bytes(out)
    man["summary"] = summary
    with open(os.path.join(out, "manifest.json"), "w") as f:
        json.dump(man, f, indent=1)
    print(json.dumps(summary, indent=1))


if __name__ == "__main__":
    main()
