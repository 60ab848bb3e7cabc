#!/usr/bin/python3
"""Sanity check of the finished set against its manifest (independent of the
rendering code path): in every noise-free, unblurred, PNG positive, the dark
blobs of the discs of in-view triplets with a semi-minor axis of at least
8 px are segmented (threshold half-way between the pad's white and black),
fitted with ellipses (cv2.fitEllipse of the outer contour; images with
shadows or occluders are left out, shadows fool the segmentation) and compared with
the ellipse fitted to the truth's projected disc boundary (cv2.projectPoints).
Also checks the file list, the class counts and the size.
Usage: verify_set.py [--dir DIR]
"""
import argparse
import json
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vslib  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dir", default=vslib.HERE)
    a = ap.parse_args()
    man = json.load(open(os.path.join(a.dir, "manifest.json")))
    pad = vslib.load_pad()
    discs = vslib.pad_discs(pad)
    errs, n_img = [], 0
    files = set()
    for e in man["images"]:
        files.add(e["file"])
        assert os.path.exists(os.path.join(a.dir, e["file"])), e["file"]
        c = e["classes"]
        if not e["positive"] or "noise-free" not in c or "jpeg" in c or "defocus" in c or "motion-blur" in c \
                or "over-exposed" in c or "vignetting" in c or "shadow-heli" in c or "shadow-post" in c \
                or "occluded" in c:    # shadows across a disc fool the threshold segmentation
            continue
        cam = vslib.Camera(os.path.join(a.dir, e["camera"]))
        img = cv2.imread(os.path.join(a.dir, e["file"]), cv2.IMREAD_GRAYSCALE)
        rvec, tvec = np.array(e["rvec"]), np.array(e["tvec"])
        th = np.linspace(0, 2 * np.pi, 720, endpoint=False)
        used = False
        for t in e["triplets"]:
            if not t["in_view"] or t["min_radius_px"] < 8:
                continue
            for d in discs[3 * t["k"]:3 * t["k"] + 3]:
                P = np.stack([d["cx"] + d["r"] * np.cos(th), d["cy"] + d["r"] * np.sin(th), 0 * th], 1)
                uv, _ = cv2.projectPoints(P, rvec, tvec, cam.K, cam.D)
                uv = uv.reshape(-1, 2).astype(np.float32)
                (ex, ey), _, _ = cv2.fitEllipse(uv)
                x0, y0 = np.floor(uv.min(0)).astype(int) - 4
                x1, y1 = np.ceil(uv.max(0)).astype(int) + 5
                x0, y0 = max(x0, 0), max(y0, 0)
                roi = img[y0:y1, x0:x1].astype(np.float64)
                hi, lo = np.percentile(roi, 97), np.percentile(roi, 3)
                if hi - lo < 20:
                    continue
                m = (roi < 0.5 * (hi + lo)).astype(np.uint8)
                cs, _ = cv2.findContours(m, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
                if not cs:
                    continue
                cc = max(cs, key=cv2.contourArea)
                if len(cc) < 6:
                    continue
                (fx, fy), _, _ = cv2.fitEllipse(cc.astype(np.float32))
                # contour pixels are the dark pixels' centres: the ellipse is
                # half a pixel small but centred
                errs.append(np.hypot(fx + x0 - ex, fy + y0 - ey))
                used = True
        n_img += used
    errs = np.array(errs)
    print("checked %d discs in %d images: centre error median %.3f px, 95 %% %.3f px, max %.3f px"
          % (len(errs), n_img, np.median(errs), np.percentile(errs, 95), errs.max()))
    s = man["summary"]
    assert s["images"] == len(man["images"]) == len(files)
    print("images %d (positives %d, negatives %d), whole_triplet_4px %d, size %.1f MB"
          % (s["images"], s["positives"], s["negatives"], s["whole_triplet_4px"], s["size_bytes"] / 1e6))


if __name__ == "__main__":
    main()
