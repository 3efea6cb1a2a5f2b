#!/usr/bin/env python3
"""Generates fapkit's built-in face model: face/data/builtin_face.json.

    scripts/gen_builtin_face.py > face/data/builtin_face.json

A frontal face wireframe authored for fapkit (MIT, like the rest of the project). Its
proportions follow the mean frontal face of real people (../shared/reference/
mean_face_68.tsv, in eye-distance units: ES0 = 1, origin between the pupils, +x the
face's own left, +y up, +z towards the viewer). Every frontal MPEG-4 FDP point of groups
2, 3, 4, 5, 8, 9 and 11 is a vertex; the inner lips have separate upper and lower
vertices (coincident at rest, like Candide-3) so the mouth opens; the eye openings are
closed by eyeball triangles that the eyelids can cover; depth comes from a smooth head
shape with a nose, eye sockets, cheek bones, lips and chin.

The triangulation is Delaunay on the frontal layout (with the mouth slightly open),
minus the triangles inside the mouth and outside the face outline; the script checks
that every lip and eyelid contour edge is a mesh edge and that all triangles wind
counter-clockwise seen from the front.
"""
import json
import math
import sys

# ---------------------------------------------------------------------------------------
# Points of the face's left half (x > 0), mirrored to the right; centre-line points once.
# name: FDP point of the left side (its right-side twin is derived), or None.
LEFT = [
    # eye opening contour (inner corner, upper lid, outer corner, lower lid) and pupil
    ("3.11", 0.30, -0.010), (None, 0.39, 0.050), ("3.1", 0.50, 0.072), (None, 0.60, 0.052),
    ("3.7", 0.68, -0.010), (None, 0.60, -0.052), ("3.3", 0.50, -0.062), (None, 0.39, -0.046),
    ("3.5", 0.50, 0.002),
    # ring around the eye: upper outer eyelid (crease) and lower outer eyelid
    (None, 0.23, 0.05), (None, 0.33, 0.14), ("3.13", 0.49, 0.17), (None, 0.66, 0.14),
    (None, 0.80, 0.03), (None, 0.70, -0.11), ("3.9", 0.49, -0.16), (None, 0.31, -0.12),
    # eyebrow and above it
    ("4.1", 0.33, 0.35), (None, 0.47, 0.39), ("4.3", 0.62, 0.405), (None, 0.78, 0.36),
    ("4.5", 0.90, 0.24), (None, 0.22, 0.52), (None, 0.50, 0.58), (None, 0.80, 0.54),
    # forehead, hairline, temple
    (None, 0.30, 0.88), (None, 0.68, 0.86), (None, 1.00, 0.70), ("11.3", 0.80, 1.25),
    (None, 0.40, 1.40), (None, 1.10, 0.95), (None, 1.16, 0.40), (None, 1.02, 0.15),
    # face outline (jaw) down to the chin corner
    (None, 1.06, -0.20), (None, 1.04, -0.50), (None, 0.99, -0.78), ("2.13", 0.93, -1.05),
    (None, 0.83, -1.30), (None, 0.69, -1.50), (None, 0.53, -1.62), ("2.11", 0.34, -1.70),
    # cheek
    ("5.3", 0.72, -0.33), ("5.1", 0.62, -0.72), (None, 0.88, -0.55), (None, 0.43, -0.36),
    (None, 0.80, -0.98), (None, 0.60, -1.05), (None, 0.58, -1.32), (None, 0.40, -1.47),
    (None, 0.35, -0.88),
    # nose
    ("9.7", 0.11, 0.02), ("9.13", 0.13, -0.30), (None, 0.24, -0.46), ("9.1", 0.21, -0.62),
    ("9.5", 0.11, -0.71),
    # philtrum and upper lip surroundings
    (None, 0.20, -0.84),
    # outer lips: corner, Cupid's bow high point, upper and lower midpoints
    ("8.3", 0.40, -1.11), ("8.10", 0.09, -0.955), ("8.5", 0.24, -1.000), ("8.7", 0.22, -1.215),
    # inner lips: corner, upper and lower midpoints (mouth slightly open for triangulation)
    ("2.4", 0.35, -1.10), ("2.6", 0.18, -1.060), ("2.8", 0.18, -1.115),
    # chin
    (None, 0.18, -1.42),
]
CENTRE = [
    ("11.1", 1.45), (None, 1.08), (None, 0.72), (None, 0.30), (None, 0.016), ("9.12", -0.25),
    ("9.3", -0.50), ("9.15", -0.72), (None, -0.85), ("8.1", -0.965), ("2.2", -1.050),
    ("2.3", -1.125), ("8.2", -1.260), ("2.10", -1.52), ("2.1", -1.766),
]
RIGHT_NAME = {  # left FDP point -> right twin
    "3.11": "3.8", "3.1": "3.2", "3.7": "3.12", "3.3": "3.4", "3.5": "3.6", "3.13": "3.14",
    "3.9": "3.10", "4.1": "4.2", "4.3": "4.4", "4.5": "4.6", "11.3": "11.2", "2.13": "2.14",
    "2.11": "2.12", "5.3": "5.4", "5.1": "5.2", "9.7": "9.6", "9.13": "9.14", "9.1": "9.2",
    "9.5": "9.4", "8.3": "8.4", "8.10": "8.9", "8.5": "8.6", "8.7": "8.8", "2.4": "2.5",
    "2.6": "2.7", "2.8": "2.9",
}
# At rest the inner lips meet: upper and lower inner-lip vertices take these heights.
CLOSED_LIPS = {"2.2": -1.080, "2.3": -1.080, "2.6": -1.086, "2.7": -1.086, "2.8": -1.086,
               "2.9": -1.086}


def build_points():
    pts, names = [], {}
    for name, y in CENTRE:
        if name:
            names[name] = len(pts)
        pts.append((0.0, y))
    for name, x, y in LEFT:
        for side in (1, -1):
            n = name if side == 1 else RIGHT_NAME.get(name) if name else None
            if n:
                names[n] = len(pts)
            pts.append((side * x, y))
    return pts, names


# ---------------------------------------------------------------------------------------
def circumcircle(a, b, c):
    ax, ay = a
    bx, by = b
    cx, cy = c
    d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    ux = ((ax * ax + ay * ay) * (by - cy) + (bx * bx + by * by) * (cy - ay) + (cx * cx + cy * cy) * (ay - by)) / d
    uy = ((ax * ax + ay * ay) * (cx - bx) + (bx * bx + by * by) * (ax - cx) + (cx * cx + cy * cy) * (bx - ax)) / d
    return ux, uy, (ax - ux) ** 2 + (ay - uy) ** 2


def delaunay(pts):
    """Bowyer-Watson; returns counter-clockwise triangles as index triples."""
    big = 100.0
    all_pts = list(pts) + [(-big, -big), (big, -big), (0.0, big)]
    n = len(pts)
    tris = [(n, n + 1, n + 2)]
    for i, p in enumerate(pts):
        bad = []
        for t in tris:
            ux, uy, r2 = circumcircle(*(all_pts[k] for k in t))
            if (p[0] - ux) ** 2 + (p[1] - uy) ** 2 < r2 - 1e-12:
                bad.append(t)
        edges = {}
        for t in bad:
            for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
                key = tuple(sorted(e))
                edges[key] = edges.get(key, 0) + 1
        tris = [t for t in tris if t not in bad]
        for (a, b), count in edges.items():
            if count == 1:
                tris.append((a, b, i))
    out = []
    for t in tris:
        if max(t) >= n:
            continue
        a, b, c = (pts[k] for k in t)
        area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        out.append(t if area > 0 else (t[0], t[2], t[1]))
    return out


def orient(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def crosses(a, b, c, d):
    """Segments ab and cd cross at a point interior to both."""
    return (orient(a, b, c) * orient(a, b, d) < 0) and (orient(c, d, a) * orient(c, d, b) < 0)


def ccw(t, pts):
    return t if orient(*(pts[k] for k in t)) > 0 else (t[0], t[2], t[1])


def force_edge(tris, a, b, pts):
    """Makes a-b a mesh edge by flipping the edges that cross it (Sloan's method)."""
    for _ in range(10000):
        if any(a in t and b in t for t in tris):
            return tris
        owners = {}
        for ti, t in enumerate(tris):
            for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
                owners.setdefault(tuple(sorted(e)), []).append(ti)
        flipped = False
        for (p, q), ts in owners.items():
            if len(ts) != 2 or a in (p, q) or b in (p, q):
                continue
            if not crosses(pts[a], pts[b], pts[p], pts[q]):
                continue
            r = next(k for k in tris[ts[0]] if k not in (p, q))
            s_ = next(k for k in tris[ts[1]] if k not in (p, q))
            if not crosses(pts[r], pts[s_], pts[p], pts[q]):
                continue  # not a convex quad: flip another first
            new = [ccw((r, p, s_), pts), ccw((r, s_, q), pts)]
            tris = [t for i, t in enumerate(tris) if i not in ts] + new
            flipped = True
            break
        if not flipped:
            sys.exit(f"cannot force edge {a}-{b}")
    sys.exit(f"cannot force edge {a}-{b}: too many flips")


def inside(poly, p):
    x, y = p
    hit = False
    for i in range(len(poly)):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % len(poly)]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            hit = not hit
    return hit


# ---------------------------------------------------------------------------------------
def depth(x, y):
    """z of the face surface at (x, y), in eye-distance units."""
    ax = abs(x)
    z = 0.95 * math.sqrt(max(0.0, 1 - (x / 1.30) ** 2))  # head roundness
    if y > 0.45:
        z -= 0.22 * (y - 0.45) ** 2  # forehead slopes back
    if y < -1.25:
        z -= 0.35 * (-1.25 - y) ** 2  # under the chin
    # nose: a ridge rising from the nasion to the tip, wings at the nostrils
    if -0.78 < y < 0.1:
        t = (0.1 - y) / 0.6 if y > -0.5 else max(0.0, 1 - (-0.5 - y) / 0.28)
        z += (0.06 + 0.36 * min(1.0, t)) * math.exp(-((x / (0.10 + 0.08 * min(1.0, t))) ** 2))
    z += 0.07 * math.exp(-(((ax - 0.19) / 0.07) ** 2 + ((y + 0.62) / 0.08) ** 2))
    z -= 0.16 * math.exp(-(((ax - 0.50) / 0.24) ** 2 + (y / 0.17) ** 2))  # eye sockets
    z += 0.05 * math.exp(-(((ax - 0.72) / 0.18) ** 2 + ((y + 0.33) / 0.15) ** 2))  # cheek bones
    z += 0.07 * math.exp(-((x / 0.38) ** 2 + ((y + 1.12) / 0.16) ** 2))  # lips
    z += 0.04 * math.exp(-((x / 0.30) ** 2 + ((y + 1.55) / 0.14) ** 2))  # chin
    return z


def main():
    pts, names = build_points()
    tris = delaunay(pts)

    def loop(fdps_and_points):
        return [names[n] if isinstance(n, str) else n for n in fdps_and_points]

    # Unnamed contour vertices by position.
    def at(x, y):
        for i, p in enumerate(pts):
            if abs(p[0] - x) < 1e-9 and abs(p[1] - y) < 1e-9:
                return i
        raise KeyError((x, y))

    # Counter-clockwise seen from the front (+x is the viewer's right): corner, upper
    # lip, other corner, lower lip.
    mouth = loop(["2.4", "2.6", "2.2", "2.7", "2.5", "2.9", "2.3", "2.8"])
    eyes = {}
    for side, pre in ((1, "l"), (-1, "r")):
        s = side
        eyes[pre] = [
            names["3.11" if s > 0 else "3.8"], at(s * 0.39, -0.046), names["3.3" if s > 0 else "3.4"],
            at(s * 0.60, -0.052), names["3.7" if s > 0 else "3.12"], at(s * 0.60, 0.052),
            names["3.1" if s > 0 else "3.2"], at(s * 0.39, 0.050)]
        if s < 0:
            eyes[pre].reverse()
    # Face outline: hairline centre, left side down to the chin, right side back up.
    left_outline = [(0.40, 1.40), (0.80, 1.25), (1.10, 0.95), (1.16, 0.40), (1.02, 0.15),
                    (1.06, -0.20), (1.04, -0.50), (0.99, -0.78), (0.93, -1.05), (0.83, -1.30),
                    (0.69, -1.50), (0.53, -1.62), (0.34, -1.70)]
    outline = [names["11.1"]] + [at(x, y) for x, y in left_outline] + [names["2.1"]] + \
        [at(-x, y) for x, y in reversed(left_outline)]

    # Contours become mesh edges (constrained Delaunay by flips), before any culling.
    outer_upper = loop(["8.3", "8.5", "8.10", "8.1", "8.9", "8.6", "8.4"])
    outer_lower = loop(["8.3", "8.7", "8.2", "8.8", "8.4"])
    for contour, closed in [(mouth, True), (eyes["l"], True), (eyes["r"], True), (outline, True),
                            (outer_upper, False), (outer_lower, False)]:
        n = len(contour) if closed else len(contour) - 1
        for i in range(n):
            tris = force_edge(tris, contour[i], contour[(i + 1) % len(contour)], pts)

    # Drop triangles inside the mouth and outside the outline.
    def centroid(t):
        return tuple(sum(pts[k][d] for k in t) / 3 for d in range(2))

    mouth_poly = [pts[i] for i in mouth]
    outline_poly = [pts[i] for i in outline]
    kept = []
    for t in tris:
        c = centroid(t)
        if inside(mouth_poly, c) or not inside(outline_poly, c):
            continue
        kept.append(t)
    tris = kept
    regions = []
    lips_poly = [pts[i] for i in loop(["8.3", "8.5", "8.10", "8.1", "8.9", "8.6", "8.4", "8.8", "8.2", "8.7"])]
    for t in tris:
        c = centroid(t)
        eye = any(inside([pts[i] for i in eyes[k]], c) for k in eyes)
        regions.append("eye" if eye else "lip" if inside(lips_poly, c) else "skin")

    # Every contour edge must be a mesh edge.
    edges = set()
    for t in tris:
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            edges.add((min(a, b), max(a, b)))
    for name, contour in [("mouth", mouth), ("left eye", eyes["l"]), ("right eye", eyes["r"]),
                          ("outline", outline)]:
        for i in range(len(contour)):
            a, b = contour[i], contour[(i + 1) % len(contour)]
            if (min(a, b), max(a, b)) not in edges:
                sys.exit(f"{name} contour edge {a}-{b} {pts[a]}-{pts[b]} is not a mesh edge")
    for contour in (outer_upper, outer_lower):
        for a, b in zip(contour, contour[1:]):
            if (min(a, b), max(a, b)) not in edges:
                sys.exit(f"outer lip edge {a}-{b} {pts[a]}-{pts[b]} is not a mesh edge")

    # Close the mouth at rest, then give every vertex its depth.
    verts = []
    by_index = {v: k for k, v in names.items()}
    for i, (x, y) in enumerate(pts):
        n = by_index.get(i)
        if n in CLOSED_LIPS:
            y = CLOSED_LIPS[n]
        verts.append([x, y, depth(x, y)])
    # Eyeballs sit just behind the lids; the pupil bulges a little.
    for k in eyes:
        for i in eyes[k]:
            verts[i][2] += 0.01
    verts[names["3.5"]][2] = verts[names["3.1"]][2] - 0.005
    verts[names["3.6"]][2] = verts[names["3.2"]][2] - 0.005

    xs = [v[0] for v in verts]
    ys = [v[1] for v in verts]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    uvs = [[(v[0] - x0) / (x1 - x0), (v[1] - y0) / (y1 - y0)] for v in verts]

    # FAP drivers beyond each FAP's own FDP point: the lids move as a whole, the jaw
    # carries the lower lip and chin, the brows move as a piece.
    def named(x, y):
        return at(x, y)

    drivers = {}

    def drive(fap, items):
        drivers[str(fap)] = [[names[v] if isinstance(v, str) else v, w] for v, w in items]

    for s, up_lid, lo_lid, fu, fl in ((1, "3.1", "3.3", 19, 21), (-1, "3.2", "3.4", 20, 22)):
        drive(fu, [(up_lid, 1.0), (named(s * 0.39, 0.050), 0.8), (named(s * 0.60, 0.052), 0.8)])
        drive(fl, [(lo_lid, 1.0), (named(s * 0.39, -0.046), 0.8), (named(s * 0.60, -0.052), 0.8)])
    drive(3, [("2.1", 1.0), ("2.10", 1.0), ("2.11", 0.8), ("2.12", 0.8), ("2.3", 0.8),
              ("2.8", 0.75), ("2.9", 0.75), ("8.2", 0.85), ("8.7", 0.75), ("8.8", 0.75),
              (named(0.18, -1.42), 0.9), (named(-0.18, -1.42), 0.9), (named(0.40, -1.47), 0.6),
              (named(-0.40, -1.47), 0.6), (named(0.53, -1.62), 0.5), (named(-0.53, -1.62), 0.5)])
    for s, fi, fm, fo, names3 in ((1, 31, 33, 35, ("4.1", "4.3", "4.5")),
                                  (-1, 32, 34, 36, ("4.2", "4.4", "4.6"))):
        drive(fi, [(names3[0], 1.0), (named(s * 0.47, 0.39), 0.5), (named(s * 0.22, 0.52), 0.4)])
        drive(fm, [(names3[1], 1.0), (named(s * 0.47, 0.39), 0.5), (named(s * 0.78, 0.36), 0.5),
                   (named(s * 0.50, 0.58), 0.4)])
        drive(fo, [(names3[2], 1.0), (named(s * 0.78, 0.36), 0.5), (named(s * 0.80, 0.54), 0.4)])

    # Anchors: the skull does not move with expressions.
    anchors = [names["11.1"], names["11.2"], names["11.3"]] + [at(s * x, y) for s in (1, -1)
               for x, y in [(0.40, 1.40), (1.10, 0.95), (1.16, 0.40), (1.02, 0.15), (1.06, -0.20),
                            (0.30, 0.88), (0.68, 0.86), (1.00, 0.70)]] + [at(0, 1.08), at(0, 0.72)]

    model = {
        "format": "fapkit.face",
        "version": 1,
        "name": "fapkit-builtin",
        "description": "fapkit's built-in frontal face (MIT); units: eye distance = 1, +x the face's left, +y up, +z out",
        "vertices": [[round(c, 5) for c in v] for v in verts],
        "uvs": [[round(c, 5) for c in uv] for uv in uvs],
        "triangles": [list(t) for t in tris],
        "regions": regions,
        "fdp": {k: [v] for k, v in sorted(names.items(), key=lambda kv: [int(p) for p in kv[0].split(".")])},
        "fdp_extra": {"7.1": [0.0, -0.4, -0.9]},
        "mouth_loop": mouth,
        "eye_loops": [eyes["l"], eyes["r"]],
        "anchors": anchors,
        "drivers": drivers,
        "eyeball_radius": 0.19,
    }
    json.dump(model, sys.stdout, indent=None, separators=(",", ":"))
    sys.stdout.write("\n")
    print(f"built-in face: {len(verts)} vertices, {len(tris)} triangles, {len(names)} FDP points",
          file=sys.stderr)


if __name__ == "__main__":
    main()
