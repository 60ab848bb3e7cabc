"""POV-Ray scene text for one image (main pass and ID pass).

A scene is a plain dict (see make_set.py); all positions are in the pad
frame (metres, +z up) and converted with vslib.pv to POV-Ray axes."""
import math

from vslib import pv

# ID pass colours (red channel, 8-bit): ground 0, board white 1,
# disc (k, j) of the real pad 10 + 3k + j, other painted discs 30,
# occluders: helicopter 50, post 51, object on the pad 52, other 53.
ID_GROUND, ID_WHITE, ID_OTHERDISC = 0, 1, 30
ID_HELI, ID_POST, ID_OCC, ID_OTHER = 50, 51, 52, 53
OCCLUDER_IDS = (ID_HELI, ID_POST, ID_OCC, ID_OTHER)
PAD_TOP = 0.0          # printed face at z = 0
PAD_THICK = 0.003
GROUND_Z = -0.004


def disc_id(k, j):
    return 10 + 3 * k + j


def idcol(i):
    return "rgb <%d, 0, 0>/255" % i


def _cyl(cx, cy, r):
    return "cylinder { %s, %s, %.9f }" % (pv((cx, cy, -1.0)), pv((cx, cy, 1.0)), r)


def board_pigment(board, idpass):
    """Pigment of a white board with black discs (optionally white inner discs)."""
    discs = board["discs"]
    if not idpass:
        if not discs:
            return "pigment { rgb PADW }"
        parts = []
        for d in discs:
            if d.get("r_in", 0) > 0:
                parts.append("difference { %s %s }" % (_cyl(d["cx"], d["cy"], d["r"]),
                                                        _cyl(d["cx"], d["cy"], d["r_in"])))
            else:
                parts.append(_cyl(d["cx"], d["cy"], d["r"]))
        if len(parts) == 1:
            parts.append(_cyl(1e3, 1e3, 1e-3))
        return ("pigment { object { union {\n    %s\n  } rgb PADW rgb PADB } }"
                % "\n    ".join(parts))
    # ID pass: nested object patterns, the whole disc (inner disc included)
    pig = "pigment { %s }" % idcol(ID_WHITE)
    for d in discs:
        i = disc_id(d["k"], d["j"]) if d.get("k") is not None else ID_OTHERDISC
        pig = "pigment { object { %s %s pigment { %s } } }" % (_cyl(d["cx"], d["cy"], d["r"]), pig, idcol(i))
    return pig


def board_text(board, idpass):
    hx, hy = board["hx"], board["hy"]
    tex = ("texture { %s finish { %s } }" % (board_pigment(board, idpass),
                                            "F_ID" if idpass else "F_M"))
    return "box { %s, %s\n  %s\n}\n" % (pv((-hx, -hy, PAD_TOP - PAD_THICK)), pv((hx, hy, PAD_TOP)), tex)


def grey_tex(g, idpass, oid):
    if idpass:
        return "texture { pigment { %s } finish { F_ID } }" % idcol(oid)
    return "texture { pigment { rgb %.4f } finish { F_M } }" % g


def object_text(o, idpass):
    t = o["type"]
    if t == "heli":
        body = grey_tex(o["grey"], idpass, ID_HELI)
        return ("object { Heli(%.3f, %s) rotate y*%.4f translate %s }\n"
                % (o["rotor_deg"], body, o["heading_deg"], pv(o["pos"])))
    if t == "post":
        tex = grey_tex(o["grey"], idpass, ID_POST)
        s = "cylinder { %s, %s, %.4f %s }\n" % (pv((o["x"], o["y"], GROUND_Z)),
                                                 pv((o["x"], o["y"], o["h"])), o["r"], tex)
        if o.get("sign"):
            a = math.radians(o["sign_deg"])
            dx, dy = 0.35 * math.cos(a), 0.35 * math.sin(a)
            s += ("cylinder { %s, %s, 0.012 %s }\n" %
                  (pv((o["x"] - dx, o["y"] - dy, o["h"] - 0.25)), pv((o["x"] + dx, o["y"] + dy, o["h"] - 0.25)), tex))
        return s
    if t == "skid":
        tex = grey_tex(o["grey"], idpass, ID_OCC)
        a = math.radians(o["angle_deg"])
        ux, uy = math.cos(a), math.sin(a)
        nx, ny = -uy, ux
        s = ""
        L, z, r = o["length"], o["z"], o["r"]
        for side in ([0.0] if o["single"] else [-o["gap"] / 2, o["gap"] / 2]):
            cx, cy = o["x"] + side * nx, o["y"] + side * ny
            p0 = (cx - ux * L / 2, cy - uy * L / 2, z)
            p1 = (cx + ux * L / 2, cy + uy * L / 2, z)
            s += "cylinder { %s, %s, %.4f %s }\n" % (pv(p0), pv(p1), r, tex)
            # two struts going up
            for f in (-0.25, 0.25):
                q0 = (cx + ux * L * f, cy + uy * L * f, z)
                q1 = (cx + ux * L * f - side * nx * 0.6, cy + uy * L * f - side * ny * 0.6, z + 0.45)
                s += "cylinder { %s, %s, %.4f %s }\n" % (pv(q0), pv(q1), r * 0.8, tex)
        return s
    if t == "foot":
        tex = grey_tex(o["grey"], idpass, ID_OCC)
        a = o["angle_deg"]
        # shoe: ellipsoid 0.28 x 0.10 x 0.11 m resting on the pad; shin above the heel
        return ("union { sphere { 0, 1 scale <0.14, 0.055, 0.05> translate <0.02, 0.055, 0> }\n"
                "  cylinder { <-0.07, 0.05, 0>, <-0.09, 0.75, 0>, 0.055 }\n"
                "  %s rotate y*%.3f translate %s }\n" % (tex, a, pv((o["x"], o["y"], 0.0))))
    if t == "box":
        tex = grey_tex(o["grey"], idpass, ID_OCC if o.get("on_pad", True) else ID_OTHER)
        return ("box { <%.4f, 0, %.4f>, <%.4f, %.4f, %.4f> %s rotate y*%.3f translate %s }\n"
                % (-o["sx"] / 2, -o["sy"] / 2, o["sx"] / 2, o["sz"], o["sy"] / 2, tex,
                   o["angle_deg"], pv((o["x"], o["y"], o.get("z0", 0.0)))))
    if t == "stripe":     # painted road marking on the ground
        if idpass:
            return ""
        a = o["angle_deg"]
        return ("box { <%.4f, %.5f, %.4f>, <%.4f, %.5f, %.4f> texture { pigment { rgb %.3f } finish { F_M } } "
                "rotate y*%.3f translate %s }\n"
                % (-o["length"] / 2, GROUND_Z, -o["width"] / 2, o["length"] / 2, GROUND_Z + 0.0015,
                   o["width"] / 2, o["grey"], a, pv((o["x"], o["y"], 0.0))))
    if t == "manhole":
        if idpass:
            return ""
        return ("cylinder { %s, %s, %.4f texture { pigment { granite scale 0.02 colour_map { [0 rgb 0.04] [1 rgb 0.12] } } finish { F_M } } }\n"
                % (pv((o["x"], o["y"], GROUND_Z)), pv((o["x"], o["y"], GROUND_Z + 0.0015)), o["r"]))
    raise ValueError(t)


def scene_text(sc, cam_block, idpass=False):
    out = ["#version 3.7;\n",
           "global_settings { assumed_gamma 1.0 ambient_light rgb 1 max_trace_level 5 }\n",
           "#declare SKY = %.6f;\n#declare PADW = %.4f;\n#declare PADB = %.4f;\n"
           % (sc["sky"], sc["padw"], sc["padb"]),
           "#declare GSEED = <%.3f, %.3f, %.3f>;\n" % tuple(sc["gseed"]),
           '#include "common.inc"\n',
           cam_block]
    if not idpass:
        d = sc["sun_dir"]
        out.append("light_source { %s, rgb %.6f parallel point_at <0, 0, 0> }\n"
                   % (pv([1e5 * d[0], 1e5 * d[1], 1e5 * d[2]]), sc["sun_irr"]))
        out.append("background { rgb 0.5 }\n")
    else:
        out.append("background { rgb 0 }\n")
    if sc["ground"] is not None:
        tex = ("texture { pigment { %s } finish { F_ID } }" % idcol(ID_GROUND)) if idpass \
            else "texture { T_%s }" % sc["ground"].capitalize()
        out.append("plane { y, %.4f %s }\n" % (GROUND_Z, tex))
    for b in sc["boards"]:
        out.append(board_text(b, idpass))
    for o in sc["objects"]:
        out.append(object_text(o, idpass))
    return "".join(out)
