"""Shared code of the independent vision test set (POV-Ray + numpy/OpenCV).

Nothing here uses the alight project's code; only the pad description file
(pads/witas5.xml) and the camera YAML layout are read.

Conventions (see README.md):
  pad frame : right-handed, origin at the pad centre on the printed face, +z up
              (out of the printed face), +y towards disc 0 of triplet 0.
  camera    : OpenCV, x_cam = R x_pad + t, x right, y down, z forward.
  pixels    : OpenCV, centre of the top-left pixel is (0, 0).
  POV-Ray   : left-handed world; a pad-frame point (x, y, z) is written to
              POV-Ray as <x, z, y> (POV +y is up).  The POV camera is given by
              explicit location / direction / right / up vectors (no look_at),
              so POV-Ray's primary ray for pixel column i, row j is
              direction + ((i+0.5)/W - 0.5) right + (0.5 - (j+0.5)/H) up
              (verified by check_projection.py).
"""
import math
import os
import subprocess
import time
import xml.etree.ElementTree as ET

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
PAD_XML = os.path.join(REPO, "pads", "witas5.xml")


# ----------------------------------------------------------------------------
# pad
# ----------------------------------------------------------------------------
def load_pad(path=PAD_XML):
    root = ET.parse(path).getroot()
    pad = {
        "name": root.get("name"),
        "size_m": float(root.get("size_m")),
        "inner_ratios": [float(v) for v in root.get("inner_ratios").split()],
        "triplets": [],
    }
    for t in root.findall("triplet"):
        pad["triplets"].append({
            "disc_radius_m": float(t.get("disc_radius_m")),
            "side_m": float(t.get("side_m")),
            "rotation_deg": float(t.get("rotation_deg")),
            "codes": [int(c) for c in t.get("codes").split()],
        })
    return pad


def pad_discs(pad, codes_override=None, mirror=False):
    """List of discs: dict(k, j, cx, cy, r, r_in) in the pad frame (metres).

    codes_override: list (per triplet) of 3 codes to paint instead of the
    real ones (wrong-code negatives).  mirror: x -> -x (mirror negative)."""
    discs = []
    for k, t in enumerate(pad["triplets"]):
        R = t["side_m"] / math.sqrt(3.0)
        codes = codes_override[k] if codes_override is not None else t["codes"]
        for j in range(3):
            phi = math.radians(90.0 + 120.0 * j + t["rotation_deg"])
            cx, cy = R * math.cos(phi), R * math.sin(phi)
            if mirror:
                cx = -cx
            r = t["disc_radius_m"]
            discs.append({"k": k, "j": j, "cx": cx, "cy": cy, "r": r,
                          "r_in": pad["inner_ratios"][codes[j]] * r})
    return discs


# ----------------------------------------------------------------------------
# cameras
# ----------------------------------------------------------------------------
CAM_YAML = """%YAML:1.0
---
# {comment}
image_width: {w}
image_height: {h}
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ {fx:.6f}, 0., {cx:.6f}, 0., {fy:.6f}, {cy:.6f}, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ {d0}, {d1}, {d2}, {d3}, {d4} ]
"""


def write_camera(path, w, h, K, D, comment):
    with open(path, "w") as f:
        f.write(CAM_YAML.format(comment=comment, w=w, h=h, fx=K[0, 0], fy=K[1, 1],
                                cx=K[0, 2], cy=K[1, 2],
                                d0=repr(float(D[0])), d1=repr(float(D[1])),
                                d2=repr(float(D[2])), d3=repr(float(D[3])),
                                d4=repr(float(D[4]))))


class Camera:
    def __init__(self, path, name=None):
        fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
        self.w = int(fs.getNode("image_width").real())
        self.h = int(fs.getNode("image_height").real())
        self.K = fs.getNode("camera_matrix").mat().astype(np.float64)
        self.D = fs.getNode("distortion_coefficients").mat().astype(np.float64).ravel()
        fs.release()
        self.path = path
        self.name = name or os.path.splitext(os.path.basename(path))[0]
        self.fx, self.fy = self.K[0, 0], self.K[1, 1]
        self.cx, self.cy = self.K[0, 2], self.K[1, 2]


def distort_norm(x, y, D):
    k1, k2, p1, p2, k3 = D
    r2 = x * x + y * y
    rad = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2
    xd = x * rad + 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
    yd = y * rad + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
    return xd, yd


def undistort_norm(xd, yd, D, iters=60):
    """Exact inverse of OpenCV's distortion model by Newton iteration."""
    k1, k2, p1, p2, k3 = D
    x = np.array(xd, dtype=np.float64, copy=True)
    y = np.array(yd, dtype=np.float64, copy=True)
    for _ in range(iters):
        r2 = x * x + y * y
        rad = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2
        g = 2 * k1 + 4 * k2 * r2 + 6 * k3 * r2 * r2
        fx_ = x * rad + 2 * p1 * x * y + p2 * (r2 + 2 * x * x) - xd
        fy_ = y * rad + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y - yd
        a = rad + g * x * x + 2 * p1 * y + 6 * p2 * x
        b = g * x * y + 2 * p1 * x + 2 * p2 * y
        d = rad + g * y * y + 6 * p1 * y + 2 * p2 * x
        det = a * d - b * b
        dx = (d * fx_ - b * fy_) / det
        dy = (-b * fx_ + a * fy_) / det
        x -= dx
        y -= dy
        if np.max(np.abs(dx)) < 1e-14 and np.max(np.abs(dy)) < 1e-14:
            break
    return x, y


def pixel_to_norm(cam, u, v):
    xd = (np.asarray(u, dtype=np.float64) - cam.cx) / cam.fx
    yd = (np.asarray(v, dtype=np.float64) - cam.cy) / cam.fy
    return undistort_norm(xd, yd, cam.D)


def project(cam, rvec, tvec, P):
    """Project Nx3 pad-frame points; returns (uv Nx2, z_cam N)."""
    R, _ = cv2.Rodrigues(np.asarray(rvec, dtype=np.float64))
    Pc = np.asarray(P, dtype=np.float64) @ R.T + np.asarray(tvec, dtype=np.float64).ravel()
    z = Pc[:, 2]
    x = Pc[:, 0] / z
    y = Pc[:, 1] / z
    xd, yd = distort_norm(x, y, cam.D)
    return np.stack([cam.fx * xd + cam.cx, cam.fy * yd + cam.cy], axis=1), z


# ----------------------------------------------------------------------------
# the ideal pinhole render that the target camera is resampled from
# ----------------------------------------------------------------------------
class Plan:
    """Pinhole render geometry for one target camera.

    The pinhole image has the target's optical axis, square pixels, focal f
    pixels and its principal point at the image centre ((W-1)/2, (H-1)/2).
    ss: sub-samples per target pixel per axis (area average)."""

    def __init__(self, cam, S, ss, margin=3):
        self.cam, self.S, self.ss = cam, S, ss
        w, h = cam.w, cam.h
        # local magnification |d pixel / d normalised| over the image
        uu, vv = np.meshgrid(np.linspace(-0.5, w - 0.5, 41), np.linspace(-0.5, h - 0.5, 31))
        x, y = pixel_to_norm(cam, uu.ravel(), vv.ravel())
        e = 1e-6
        mags = []
        for (ddx, ddy) in ((e, 0), (0, e)):
            xd1, yd1 = distort_norm(x + ddx, y + ddy, cam.D)
            xd0, yd0 = distort_norm(x, y, cam.D)
            mags.append(np.hypot(cam.fx * (xd1 - xd0), cam.fy * (yd1 - yd0)) / e)
        mag = max(np.max(mags[0]), np.max(mags[1]))
        self.f = S * mag
        # footprint of the whole target image (pixel edges) in normalised coords
        bu = np.concatenate([np.linspace(-0.5, w - 0.5, 400), np.full(300, w - 0.5),
                             np.linspace(-0.5, w - 0.5, 400), np.full(300, -0.5)])
        bv = np.concatenate([np.full(400, -0.5), np.linspace(-0.5, h - 0.5, 300),
                             np.full(400, h - 0.5), np.linspace(-0.5, h - 0.5, 300)])
        bx, by = pixel_to_norm(cam, bu, bv)
        ax = max(abs(bx.min()), abs(bx.max()), abs(x.min()), abs(x.max()))
        ay = max(abs(by.min()), abs(by.max()), abs(y.min()), abs(y.max()))
        self.W = 2 * int(math.ceil(ax * self.f + margin))
        self.H = 2 * int(math.ceil(ay * self.f + margin))
        self.pcx = (self.W - 1) / 2.0
        self.pcy = (self.H - 1) / 2.0
        self._maps = None
        self._nn = None

    def pov_camera(self, R, C):
        """POV-Ray camera block for rotation R (pad->cam) and centre C (pad frame)."""
        r1, r2, r3 = R[0], R[1], R[2]
        right = r1 * (self.W / self.f)
        up = -r2 * (self.H / self.f)
        return ("camera { perspective\n  location %s\n  direction %s\n  right %s\n  up %s\n}\n"
                % (pv(C), pv(r3), pv(right), pv(up)))

    def maps(self):
        """Sub-sample positions in the pinhole image, shape (ss*ss, h, w)."""
        if self._maps is None:
            cam, n = self.cam, self.ss
            offs = (np.arange(n) + 0.5) / n - 0.5
            px, py = [], []
            vv, uu = np.mgrid[0:cam.h, 0:cam.w].astype(np.float64)
            for oy in offs:
                for ox in offs:
                    x, y = pixel_to_norm(cam, uu + ox, vv + oy)
                    px.append(x * self.f + self.pcx)
                    py.append(y * self.f + self.pcy)
            self._maps = (np.array(px), np.array(py))
        return self._maps

    def resample(self, img):
        """Area-average (ss x ss sub-samples, bilinear) a float pinhole image."""
        px, py = self.maps()
        H, W = img.shape[:2]
        out = np.zeros(px.shape[1:], dtype=np.float64)
        for s in range(px.shape[0]):
            x, y = px[s], py[s]
            x0 = np.floor(x).astype(np.int64)
            y0 = np.floor(y).astype(np.int64)
            ax = x - x0
            ay = y - y0
            x0c = np.clip(x0, 0, W - 1); x1c = np.clip(x0 + 1, 0, W - 1)
            y0c = np.clip(y0, 0, H - 1); y1c = np.clip(y0 + 1, 0, H - 1)
            out += ((1 - ay) * ((1 - ax) * img[y0c, x0c] + ax * img[y0c, x1c])
                    + ay * ((1 - ax) * img[y1c, x0c] + ax * img[y1c, x1c]))
        return out / px.shape[0]

    def nearest(self, img):
        """Nearest-neighbour sample at the target pixel centres (ID pass)."""
        if self._nn is None:
            cam = self.cam
            vv, uu = np.mgrid[0:cam.h, 0:cam.w].astype(np.float64)
            x, y = pixel_to_norm(cam, uu, vv)
            ix = np.clip(np.rint(x * self.f + self.pcx).astype(np.int64), 0, self.W - 1)
            iy = np.clip(np.rint(y * self.f + self.pcy).astype(np.int64), 0, self.H - 1)
            self._nn = (iy, ix)
        return img[self._nn]


def pixel_rays(cam):
    """Unit-z rays (x, y, 1) of all target pixel centres, shape (h, w, 3)."""
    vv, uu = np.mgrid[0:cam.h, 0:cam.w].astype(np.float64)
    x, y = pixel_to_norm(cam, uu, vv)
    return np.stack([x, y, np.ones_like(x)], axis=-1)


# ----------------------------------------------------------------------------
# POV-Ray helpers
# ----------------------------------------------------------------------------
def pv(v):
    """pad-frame vector -> POV-Ray vector text (x, z, y)."""
    return "<%.9f, %.9f, %.9f>" % (v[0], v[2], v[1])


def pvs(v):
    """a POV vector given in POV axes already."""
    return "<%.9f, %.9f, %.9f>" % tuple(v)


AA_OPTS = ["+A0.2", "+AM1", "+R4", "-J", "Antialias_Gamma=1.0"]


def povray(scene_text, out_png, W, H, workdir, aa=True, bits=16, log=None):
    """Render scene_text with POV-Ray (nice 10, one thread). Returns seconds."""
    os.makedirs(workdir, exist_ok=True)
    pov = out_png[:-4] + ".pov"
    with open(pov, "w") as f:
        f.write(scene_text)
    args = ["nice", "-n", "10", "povray", "+I" + pov, "+O" + out_png,
            "+W%d" % W, "+H%d" % H, "+FN%d" % bits, "+WT1", "-D", "-V", "+Q9",
            "File_Gamma=1.0", "Output_Alpha=off", "+L" + HERE + "/pov"]
    args += AA_OPTS if aa else ["-A"]
    t0 = time.time()
    r = subprocess.run(args, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    dt = time.time() - t0
    if r.returncode != 0 or not os.path.exists(out_png):
        raise RuntimeError("povray failed on %s:\n%s" % (pov, r.stderr.decode()[-3000:]))
    return dt


def read_linear_grey(png):
    """16-bit linear RGB PNG -> float luminance (Rec.709 weights)."""
    a = cv2.imread(png, cv2.IMREAD_UNCHANGED).astype(np.float64) / 65535.0
    return 0.0722 * a[:, :, 0] + 0.7152 * a[:, :, 1] + 0.2126 * a[:, :, 2]


def read_ids(png):
    a = cv2.imread(png, cv2.IMREAD_UNCHANGED)
    return a[:, :, 2].astype(np.int32)   # red channel (OpenCV is BGR)


# ----------------------------------------------------------------------------
# poses
# ----------------------------------------------------------------------------
def look_rotation(C, target, roll_rad):
    """R (pad->cam) looking from C at target, image 'down' towards -z of the
    pad frame as far as possible, then rolled about the optical axis."""
    z = np.asarray(target, float) - np.asarray(C, float)
    z /= np.linalg.norm(z)
    down = np.array([0.0, 0.0, -1.0])
    y = down - z * np.dot(down, z)
    if np.linalg.norm(y) < 1e-6:        # looking straight down
        y = np.array([0.0, -1.0, 0.0]) - z * np.dot([0.0, -1.0, 0.0], z)
    y /= np.linalg.norm(y)
    x = np.cross(y, z)
    R0 = np.stack([x, y, z])            # rows: camera axes in the pad frame
    c, s = math.cos(roll_rad), math.sin(roll_rad)
    Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    return Rz @ R0


def rot_a_to_b(a, b):
    a = np.asarray(a, float) / np.linalg.norm(a)
    b = np.asarray(b, float) / np.linalg.norm(b)
    v = np.cross(a, b)
    c = float(np.dot(a, b))
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3)
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx * (1.0 / (1.0 + c))


def pose_for_pixel(cam, C, target, u, v, roll_rad):
    """R, t such that `target` (pad frame) is imaged at pixel (u, v)."""
    R0 = look_rotation(C, target, roll_rad)
    x, y = pixel_to_norm(cam, np.array([u]), np.array([v]))
    d = np.array([x[0], y[0], 1.0])
    R = rot_a_to_b([0, 0, 1.0], d) @ R0
    t = -R @ np.asarray(C, float)
    return R, t
