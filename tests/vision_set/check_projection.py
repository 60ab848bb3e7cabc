#!/usr/bin/python3
"""Checks that images rendered by the set's pipeline (POV-Ray pinhole render +
resampling into the target camera) obey the stated projection exactly.

1. POV-Ray's primary-ray convention: a plane whose pigment encodes x (or y)
   linearly is rendered without anti-aliasing; the value of each pixel gives
   the ray through it, compared with direction + ((i+0.5)/W-0.5) right +
   (0.5-(j+0.5)/H) up.
2. The full pipeline: a large black disc and a black square on a white board,
   flat lit (no sun, ambient only) seen obliquely, through every camera of the
   set (and pinhole versions of two of them).  Sub-pixel edge points (50 %
   level, linear interpolation between neighbouring pixels) are compared with
   the exact projection:
   - pinhole: algebraic conic fit (normalised points) vs the exact conic
     C = H^-T Q H^-1, H = K [r1 r2 t], compared by their centres; the square's
     corners from line fits vs the projected corners; the distance of every
     edge point from the exact boundary;
   - distorted: the distance of every edge point from the densely projected
     (cv2.projectPoints) exact boundary of the disc and of the square.
Usage: check_projection.py [--out DIR]   (writes check_projection.json)
"""
import argparse
import json
import math
import os
import sys
import time

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vslib          # noqa: E402
import scene          # noqa: E402

HERE = vslib.HERE


def probe_pov_convention(work):
    W, H = 64, 48
    errs = []
    for axis in ("x", "y"):
        txt = ("#version 3.7;\nglobal_settings { assumed_gamma 1.0 ambient_light 1 }\n"
               "camera { perspective location <0,0,0> direction <0,0,1> right <1.6,0,0> up <0,1.2,0> }\n"
               "plane { z, 1 texture { pigment { function { 0.25 + %s*0.25 } colour_map { [0 rgb 0][1 rgb 1] } }"
               " finish { ambient 1 diffuse 0 } } }\n" % axis)
        png = os.path.join(work, "probe_%s.png" % axis)
        vslib.povray(txt, png, W, H, work, aa=False)
        a = cv2.imread(png, cv2.IMREAD_UNCHANGED)[:, :, 2].astype(np.float64) / 65535.0
        meas = (a - 0.25) / 0.25
        j, i = np.mgrid[0:H, 0:W]
        if axis == "x":
            exp = ((i + 0.5) / W - 0.5) * 1.6
            pitch = 1.6 / W
        else:
            exp = (0.5 - (j + 0.5) / H) * 1.2
            pitch = 1.2 / H
        errs.append(float(np.max(np.abs(meas - exp)) / pitch))
    return errs          # in pixels


EDGE_SIGMA = 1.0


def edge_points(img, sigma=EDGE_SIGMA):
    """50 % crossings between horizontally / vertically adjacent pixels of the
    image smoothed by a Gaussian of sigma px (a symmetric smoothing leaves a
    straight edge's 50 % line in place; it lowers the scatter of the linear
    interpolation between two pixels)."""
    if sigma > 0:
        img = cv2.GaussianBlur(img, (0, 0), sigma)
    a = img - 0.5
    pts = []
    s = a[:, :-1] * a[:, 1:] < 0
    jj, ii = np.nonzero(s)
    f = a[jj, ii] / (a[jj, ii] - a[jj, ii + 1])
    pts.append(np.stack([ii + f, jj.astype(float)], 1))
    s = a[:-1, :] * a[1:, :] < 0
    jj, ii = np.nonzero(s)
    f = a[jj, ii] / (a[jj, ii] - a[jj + 1, ii])
    pts.append(np.stack([ii.astype(float), jj + f], 1))
    return np.concatenate(pts)


def dist_to_polyline(p, poly, closed=True):
    A = poly
    B = np.roll(poly, -1, axis=0) if closed else poly[1:]
    if not closed:
        A = poly[:-1]
    AB = B - A
    L2 = np.maximum((AB ** 2).sum(1), 1e-30)
    out = np.empty(len(p))
    for s in range(0, len(p), 256):
        q = p[s:s + 256, None, :]
        tt = np.clip(((q - A[None]) * AB[None]).sum(2) / L2[None], 0, 1)
        d = q - (A[None] + tt[..., None] * AB[None])
        out[s:s + 256] = np.sqrt((d ** 2).sum(2).min(1))
    return out


def fit_conic(p):
    m = p.mean(0)
    sc = math.sqrt(2) / np.sqrt(((p - m) ** 2).sum(1)).mean()
    T = np.array([[sc, 0, -sc * m[0]], [0, sc, -sc * m[1]], [0, 0, 1]])
    q = (p - m) * sc
    x, y = q[:, 0], q[:, 1]
    A = np.stack([x * x, x * y, y * y, x, y, np.ones_like(x)], 1)
    _, _, vt = np.linalg.svd(A)
    a, b, c, d, e, f = vt[-1]
    Cn = np.array([[a, b / 2, d / 2], [b / 2, c, e / 2], [d / 2, e / 2, f]])
    return T.T @ Cn @ T


def conic_centre(C):
    return np.linalg.solve(C[:2, :2], -C[:2, 2])


def conic_axes(C):
    A, b, f = C[:2, :2], C[:2, 2], C[2, 2]
    c = np.linalg.solve(A, -b)
    k = c @ A @ c - f
    lam = np.linalg.eigvalsh(A)
    return np.sort(np.sqrt(k / lam))


def line_fit(p):
    m = p.mean(0)
    _, _, vt = np.linalg.svd(p - m)
    n = vt[-1]
    return np.array([n[0], n[1], -n @ m])


def run_case(name, cam, S, ss, pose, work, disc, square):
    R, t, C = pose
    plan = vslib.Plan(cam, S, ss)
    sc = {"sky": 1.0, "padw": 1.0, "padb": 0.0, "gseed": [0, 0, 0], "sun_dir": [0, 0, 1], "sun_irr": 0.0,
          "ground": "tarmac",
          "boards": [{"hx": 3.0, "hy": 3.0, "discs": []}], "objects": []}
    # disc + square drawn as board discs: a square is not a disc, so give the
    # board pigment directly
    sq = square
    txt = scene.scene_text(sc, plan.pov_camera(R, C))
    circ = "cylinder { %s, %s, %.9f }" % (vslib.pv((disc[0], disc[1], -1)), vslib.pv((disc[0], disc[1], 1)), disc[2])
    box = "box { %s, %s }" % (vslib.pv((sq[0] - sq[2], sq[1] - sq[2], -1)), vslib.pv((sq[0] + sq[2], sq[1] + sq[2], 1)))
    txt = txt.replace("pigment { rgb PADW }", "pigment { object { union { %s %s } rgb PADW rgb PADB } }" % (circ, box))
    png = os.path.join(work, "check_%s.png" % name)
    t0 = time.time()
    vslib.povray(txt, png, plan.W, plan.H, work)
    dt = time.time() - t0
    img = plan.resample(vslib.read_linear_grey(png))
    cv2.imwrite(os.path.join(work, "check_%s_view.png" % name), np.clip(img * 255, 0, 255).astype(np.uint8))
    np.save(os.path.join(work, "check_%s.npy" % name), img)
    rvec, _ = cv2.Rodrigues(R)
    pts = edge_points(img)
    # exact boundaries, densely projected with OpenCV
    th = np.linspace(0, 2 * np.pi, 40000, endpoint=False)
    circ3 = np.stack([disc[0] + disc[2] * np.cos(th), disc[1] + disc[2] * np.sin(th), 0 * th], 1)
    cb, _ = cv2.projectPoints(circ3, rvec, t, cam.K, cam.D)
    cb = cb.reshape(-1, 2)
    s = np.linspace(-1, 1, 10001)[:-1]
    h = sq[2]
    sq3 = np.concatenate([np.stack([sq[0] + h * s, sq[1] - h + 0 * s], 1), np.stack([sq[0] + h + 0 * s, sq[1] + h * s], 1),
                          np.stack([sq[0] - h * s, sq[1] + h + 0 * s], 1), np.stack([sq[0] - h + 0 * s, sq[1] - h * s], 1)])
    sq3 = np.concatenate([sq3, np.zeros((len(sq3), 1))], 1)
    sb, _ = cv2.projectPoints(sq3, rvec, t, cam.K, cam.D)
    sb = sb.reshape(-1, 2)
    corners3 = np.array([[sq[0] - h, sq[1] - h, 0], [sq[0] + h, sq[1] - h, 0], [sq[0] + h, sq[1] + h, 0], [sq[0] - h, sq[1] + h, 0]])
    cc, _ = cv2.projectPoints(corners3, rvec, t, cam.K, cam.D)
    cc = cc.reshape(-1, 2)
    # keep edge points away from the image border
    ok = (pts[:, 0] > 2) & (pts[:, 0] < cam.w - 3) & (pts[:, 1] > 2) & (pts[:, 1] < cam.h - 3)
    pts = pts[ok]
    dc = dist_to_polyline(pts, cb)
    ds = dist_to_polyline(pts, sb)
    dcorner = np.sqrt(((pts[:, None, :] - cc[None]) ** 2).sum(2)).min(1)
    pc = pts[dc < 1.5]
    ps = pts[(ds < 1.5) & (dcorner > 4.0)]
    res = {"camera": cam.name, "S": S, "ss": ss, "render_s": round(dt, 2),
           "disc_points": int(len(pc)), "square_points": int(len(ps)),
           "disc_edge_rms_px": float(np.sqrt(np.mean(dist_to_polyline(pc, cb) ** 2))),
           "disc_edge_max_px": float(dist_to_polyline(pc, cb).max()),
           "square_edge_rms_px": float(np.sqrt(np.mean(dist_to_polyline(ps, sb) ** 2))),
           "square_edge_max_px": float(dist_to_polyline(ps, sb).max()),
           "disc_semi_minor_px": float(min(cv2.fitEllipse(cb.astype(np.float32))[1]) / 2)}
    # signed mean offset of disc edge points (positive = outside): a bias test
    ctr = cb.mean(0)
    rr_p = np.hypot(*(pc - ctr).T)
    ang_p = np.arctan2(*(pc - ctr).T[::-1])
    ang_b = np.arctan2(*(cb - ctr).T[::-1])
    order = np.argsort(ang_b)
    rr_b = np.interp(ang_p, ang_b[order], np.hypot(*(cb - ctr).T)[order], period=2 * np.pi)
    res["disc_edge_mean_signed_px"] = float(np.mean(rr_p - rr_b))
    if not np.any(cam.D):
        H = cam.K @ np.stack([R[:, 0], R[:, 1], t], 1)
        a, b, r = disc
        Q = np.array([[1, 0, -a], [0, 1, -b], [-a, -b, a * a + b * b - r * r]])
        Hi = np.linalg.inv(H)
        Cex = Hi.T @ Q @ Hi
        Cfit = fit_conic(pc)
        res["conic_centre_error_px"] = float(np.linalg.norm(conic_centre(Cfit) - conic_centre(Cex)))
        res["conic_axes_error_px"] = [float(v) for v in np.abs(conic_axes(Cfit) - conic_axes(Cex))]
        res["conic_centre_vs_projected_circle_centre_px"] = float(np.linalg.norm(
            conic_centre(Cex) - cv2.projectPoints(np.array([[a, b, 0.0]]), rvec, t, cam.K, cam.D)[0].ravel()))
        # corners from line fits
        lines = []
        for k in range(4):
            A, B = cc[k], cc[(k + 1) % 4]
            AB = B - A
            tt = ((ps - A) @ AB) / (AB @ AB)
            dl = np.abs((ps - A) @ np.array([-AB[1], AB[0]])) / np.linalg.norm(AB)
            sel = ps[(tt > 0.05) & (tt < 0.95) & (dl < 1.5)]
            lines.append(line_fit(sel))
        errs = []
        for k in range(4):
            X = np.cross(lines[(k - 1) % 4], lines[k])
            errs.append(float(np.linalg.norm(X[:2] / X[2] - cc[k])))
        res["corner_errors_px"] = errs
    return res


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "check_projection.json"))
    ap.add_argument("--work", default="/tmp/vision_set_check")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    sys.path.insert(0, HERE)
    import make_set   # for the per-camera sampling settings
    report = {"pov_ray_centre_convention_max_error_px": probe_pov_convention(args.work), "cases": [],
              "edge_smoothing_sigma_px": EDGE_SIGMA, "pov_aa": vslib.AA_OPTS}
    print("POV-Ray pixel-centre probe, max error (x, y) px:", report["pov_ray_centre_convention_max_error_px"])
    cams = {n: vslib.Camera(os.path.join(HERE, "cameras", n + ".yaml")) for n in make_set.CAMERAS}
    cases = []
    for n in ("pal_384x288", "hd_1280x720"):
        c = vslib.Camera(os.path.join(HERE, "cameras", n + ".yaml"), name=n + "_pinhole")
        c.D = np.zeros(5)
        cases.append((c.name, c, make_set.CAMERAS[n]))
    for n in make_set.CAMERAS:
        cases.append((n, cams[n], make_set.CAMERAS[n]))
    disc = (0.25, 0.15, 0.40)
    square = (-0.55, -0.60, 0.30)
    for name, cam, cfg in cases:
        # oblique view: elevation 40 deg, azimuth 200 deg, the pattern at 60 % / 40 %
        # of the image (for the wide lens near a corner, in its strongest distortion)
        f = cam.fx
        rng = f * 0.4 / 70.0 if "tele" not in name else f * 0.4 / 110.0
        if "wide" in name:
            rng = 1.6
        el, az = math.radians(40), math.radians(200)
        C = rng * np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        u, v = (0.6 * cam.w, 0.45 * cam.h) if "wide" not in name else (0.3 * cam.w, 0.3 * cam.h)
        R, t = vslib.pose_for_pixel(cam, C, [-0.15, -0.2, 0], u, v, math.radians(12))
        r = run_case(name, cam, cfg["S"], cfg["ss"], (R, t, C), args.work, disc, square)
        r["range_m"] = round(rng, 3)
        report["cases"].append(r)
        print(json.dumps(r))
    pin = [c for c in report["cases"] if "pinhole" in c["camera"]]
    dis = [c for c in report["cases"] if "pinhole" not in c["camera"]]
    # pinhole: the fitted conic (centre, semi-axes) against the exact conic, the
    # corners from line fits, and every straight-edge point
    report["worst_pinhole_px"] = max(max(c["conic_centre_error_px"], max(c["conic_axes_error_px"]),
                                         max(c["corner_errors_px"]), c["square_edge_max_px"]) for c in pin)
    report["worst_pinhole_disc_edge_point_px"] = max(c["disc_edge_max_px"] for c in pin)
    report["worst_distorted_px"] = max(max(c["disc_edge_max_px"], c["square_edge_max_px"]) for c in dis)
    report["pass"] = bool(report["worst_pinhole_px"] <= 0.05 and report["worst_distorted_px"] <= 0.1)
    with open(args.out, "w") as fo:
        json.dump(report, fo, indent=1)
    print("worst pinhole %.4f px, worst distorted %.4f px, pass %s" % (
        report["worst_pinhole_px"], report["worst_distorted_px"], report["pass"]))


if __name__ == "__main__":
    main()
