#!/usr/bin/env python3
"""Writes the hard-case scenes of issue 6 (meshes/scenes/hard/*.toml, bad/*.toml).

Each scene starts with comment lines that tests/hard reads:
  # size: WxH            the image size the case is meant for
  # checks: TOKENS       what tests/hard asserts beyond the checks every case gets
  # expect: TEXT         the documented expectation, for people (README.md has the table)
Every case gets: no NaN/Inf, shades in [0, ka+kd+ks], unit normals on covered pixels,
on soft x {gouraud, phong, ea, ea-direct} and lavapipe x {gouraud, phong, ea}.
Tokens: ea (ea within 1e-4 of ea-direct off the SB_SKIP_NEAR_OPPOSITE pixels), cross
(soft vs lavapipe within SPEC §3's tolerance), cross-coverage (soft vs lavapipe: coverage
within the tolerance, shades only finite and in range), rule (project zone: lavapipe applies the
same nearest-endpoint rule), covered=N (soft and lavapipe cover exactly N pixels),
const (every interpolant gives shade(N0) within 1e-6), first-wins (depth ties keep the
first triangle), coverage (soft coverage equals an independent top-left-rule check),
same-as=FILE (bit-identical soft images to FILE), timed (a wall-time bound).
Run it from anywhere: python3 meshes/scenes/hard/make_hard.py
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
LIGHT = [0.3, -0.2, 1.0]


def unit(v):
    l = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return [c / l for c in v]


def rot_y(n, a):
    c, s = math.cos(a), math.sin(a)
    return [c * n[0] + s * n[2], n[1], -s * n[0] + c * n[2]]


def rot_x(n, a):
    c, s = math.cos(a), math.sin(a)
    return [n[0], c * n[1] - s * n[2], s * n[1] + c * n[2]]


def pair(theta):
    """Two unit normals at the angle theta, symmetric about a tilted axis."""
    a = rot_x([-math.sin(theta / 2), 0.0, math.cos(theta / 2)], 0.25)
    b = rot_x([math.sin(theta / 2), 0.0, math.cos(theta / 2)], 0.25)
    return a, b


def fmt(v):
    return "[" + ", ".join(repr(float(c)) for c in v) + "]"


def mesh(verts, normals, tris):
    return ("[[mesh]]\nvertices = [" + ", ".join(fmt(v) for v in verts) + "]\n"
            "normals = [" + ", ".join(fmt(n) for n in normals) + "]\n"
            "triangles = [" + ", ".join("[%d, %d, %d]" % tuple(t) for t in tris) + "]\n")


def write(name, size, checks, expect, meshes, camera=None, material=None, light=LIGHT,
          folder=HERE, raw_normals=None):
    head = ["# hard case: " + name, "# size: %dx%d" % size, "# checks: " + " ".join(checks)]
    head += ["# expect: " + line for line in expect.split("\n")]
    body = ['name = "hard-%s"' % name, 'cull = "none"', "", "[camera]"]
    body += camera or ['kind = "screen"']
    body += ["", "[light]", "direction = " + fmt(light), "", "[material]"]
    body += material or ["kd = 1.0"]
    text = "\n".join(head + body) + "\n\n" + "\n".join(meshes)
    with open(os.path.join(folder, name + ".toml"), "w") as f:
        f.write(text)


def wide(w, h, na, nb, nc, z=0.5):
    """V0 top-left, V1 top-right, V2 bottom-left: spans run the full width."""
    return [[0.25, 0.25, z], [w - 0.25, 0.25, z], [0.25, h - 0.25, z]], [na, nb, nc]


def main():
    n0 = unit([0.3, -0.2, 0.93])
    # --- normals nearly equal: sin(theta) vanishes
    v, n = wide(64, 64, n0, n0, n0)
    write("equal-0", (64, 64), ["ea", "cross", "const"],
          "theta = 0 exactly on every edge and span: every interpolant gives shade(N0) "
          "within 1e-6;\nno division by sin(theta).", [mesh(v, n, [[0, 1, 2]])])
    for tag, th in (("1e-8", 1e-8), ("1e-4", 1e-4)):
        a = n0
        b = unit(rot_y(n0, th))
        c = unit(rot_x(n0, th))
        v, n = wide(64, 64, a, b, c)
        checks = ["ea", "cross"] + (["const"] if th < 1e-6 else [])
        write("equal-" + tag, (64, 64), checks,
              "vertex normals %g rad apart: ea within 1e-4 of ea-direct, soft = lavapipe "
              "within tolerance;\nfinite (the lerp branch below 1e-9 rad, sin form above)." % th,
              [mesh(v, n, [[0, 1, 2]])])
    # --- nearly opposite
    for tag, deg in (("179", 179.0), ("179.99", 179.99)):
        a, b = pair(math.radians(deg))
        v, n = wide(256, 16, a, b, a)
        if deg < 179.5:
            checks, exp = ["ea", "cross"], ("179 deg is inside SPEC §3's defined zone (theta <= pi - 2e-3 "
                                            "is not skipped): ea within 1e-4 of ea-direct;\nsoft = lavapipe "
                                            "within tolerance for every interpolant.")
        else:
            checks, exp = ["ea", "cross", "rule"], (
                "179.99 deg is beyond pi - 1e-3 on the edge V1->V2 and most spans: the project rule "
                "(nearest endpoint,\nt < 1/2 -> a) gives finite unit normals; those pixels carry "
                "SB_SKIP_NEAR_OPPOSITE,\nand lavapipe applies the same rule (rule check).")
        write("opposite-" + tag, (256, 16), checks, exp, [mesh(v, n, [[0, 1, 2]])])
    a = [0.6, 0.0, 0.8]
    b = [-0.6, -0.0, -0.8]
    v, n = wide(256, 16, a, b, a)
    write("opposite-180", (256, 16), ["ea", "cross", "rule"],
          "exactly opposite normals (b = -a): the slerp plane is undefined; ea uses the nearest "
          "endpoint,\nphong the largest-weight vertex where the lerp vanishes; finite, unit, "
          "same rule on lavapipe.", [mesh(v, n, [[0, 1, 2]])])
    # --- long spans with wide angles
    for w in (4096, 8192, 16384):
        for tag, th in (("1rad", 1.0), ("179", math.radians(179.0))):
            a, b = pair(th)
            verts = [[0.25, 0.25, 0.5], [w - 0.25, 0.25, 0.5], [0.25, 1024.0, 0.5]]
            write("span%d-%s" % (w, tag), (w, 4), ["ea", "cross", "timed"],
                  "spans of ~%d px (V2 lies below the 4-row image) with span angle %s:\n"
                  "the float32 recurrence restarts every 64 px, so ea stays within 1e-4 of "
                  "ea-direct;\nlinear time (timed check)." % (w, tag),
                  [mesh(verts, [a, b, a], [[0, 1, 2]])])
    # --- slivers
    na, nb = pair(math.radians(120.0))
    nc = unit([0.0, 0.8, 0.6])
    write("sliver-h", (10016, 6), ["ea", "cross", "coverage"],
          "a 10000 x 1 px wedge: long spans on two rows, 120 deg between the ends; "
          "coverage exact (top-left rule).",
          [mesh([[0.5, 2.0, 0.5], [10000.5, 2.5, 0.5], [0.5, 3.0, 0.5]], [na, nb, nc], [[0, 1, 2]])])
    write("sliver-v", (6, 10016), ["ea", "cross", "coverage"],
          "a 1 x 10000 px wedge: edges 10000 rows long (the edge recurrence restarts every 64 "
          "rows); coverage exact.",
          [mesh([[2.0, 0.5, 0.5], [3.0, 0.5, 0.5], [2.5, 10000.5, 0.5]], [na, nb, nc], [[0, 1, 2]])])
    write("sliver-subpixel", (256, 8), ["ea", "cross", "coverage"],
          "sub-pixel heights: a 0.3 px tall triangle straddling the centre row 4.5 covers part "
          "of row 4;\none at 5.6..5.9 covers nothing; a 1/256 px tall one on row 6 covers at most "
          "its row.",
          [mesh([[1.0, 4.4, 0.5], [200.0, 4.6, 0.5], [1.0, 4.7, 0.5],
                 [1.0, 5.6, 0.5], [200.0, 5.7, 0.5], [1.0, 5.9, 0.5],
                 [1.0, 6.5, 0.5], [250.0, 6.5, 0.5], [1.0, 6.50390625, 0.5]],
                [na, nb, nc] * 3, [[0, 1, 2], [3, 4, 5], [6, 7, 8]])])
    # --- far corners: a triangle reaching thousands of px past the framebuffer's origin
    # (left and above the image) with only a corner inside the image. Mesa 22.3's llvmpipe
    # bins one whose box, clamped at the origin, fits in a 64-px tile to its single-tile
    # rasterizers, which overflow 32 bits on the far edge and draw nothing
    # (pipelines/vulkan/vk_pipeline.hpp, fb_origin(); issue 17's 3,000 triangles).
    fa, fb = pair(math.radians(60.0))
    fc = unit([0.0, 0.8, 0.6])
    for name, size, corner, covered, why in (
            ("corner-far-16", (12, 14), (6.5, 7.5), 42, "a 16-px block (3 edges)"),
            ("corner-far-tile", (48, 48), (40.5, 40.5), 1600, "one tile (3 edges)"),
            ("corner-far-scissor", (12, 14), (13.5, 7.5), 84, "a 16-px block with a scissor edge")):
        x, y = corner
        write(name, size, ["ea", "cross", "covered=%d" % covered],
              "a right triangle with 3000-px legs running left and up from (%g, %g): only the "
              "corner is in the image,\n%s; lavapipe drew nothing before the image sat a tile "
              "into the framebuffer." % (x, y, why),
              [mesh([[x, y, 0.5], [x - 3000.0, y, 0.5], [x, y - 3000.0, 0.5]], [fa, fb, fc],
                    [[0, 1, 2]])])
    # --- degenerate triangles
    write("degenerate", (32, 32), ["cross", "covered=0"],
          "zero area (one point), collinear points, a repeated vertex, two vertices closer than "
          "1/512 px,\nand a zero-height triangle on the pixel-centre row 5.5: all have zero "
          "snapped area and cover nothing.",
          [mesh([[10.5, 10.5, 0.5], [3.0, 3.0, 0.5], [20.0, 12.0, 0.5], [37.0, 21.0, 0.5],
                 [4.0, 20.0, 0.5], [28.0, 28.0, 0.5], [4.001, 20.001, 0.5],
                 [2.0, 5.5, 0.5], [30.0, 5.5, 0.5], [16.0, 5.5, 0.5]],
                [n0, na, nb, nc, na, nb, nc, na, nb, nc],
                [[0, 0, 0], [1, 2, 3], [1, 1, 3], [4, 5, 6], [7, 8, 9]])])
    # --- the near plane (perspective camera at the origin looking down -z, near 1)
    cam = ['kind = "perspective"', "eye = [0.0, 0.0, 0.0]", "target = [0.0, 0.0, -1.0]",
           "frustum = [-1.0, 1.0, -1.0, 1.0, 1.0, 100.0]"]
    write("near-cross", (128, 128), ["ea", "cross"],
          "triangles crossing the near plane (one vertex between the eye and the near plane, one "
          "behind the eye):\nclipped in clip space, never wrapped; soft and lavapipe agree on "
          "coverage (the shades of clipped pixels\nneed only be finite and in range).",
          [mesh([[-3.0, -2.0, -6.0], [3.0, -2.0, -6.0], [0.0, 1.0, -0.5],
                 [-2.0, 1.0, -4.0], [2.0, 1.5, -4.0], [0.5, 3.0, 2.0]],
                [na, nb, nc, nc, na, nb], [[0, 1, 2], [3, 4, 5]])], camera=cam)
    write("near-behind", (64, 64), ["cross", "covered=0"],
          "a triangle wholly behind the eye and one between the eye and the near plane: "
          "both cover nothing.",
          [mesh([[-1.0, -1.0, 2.0], [1.0, -1.0, 2.0], [0.0, 1.0, 3.0],
                 [-0.5, -0.5, -0.5], [0.5, -0.5, -0.5], [0.0, 0.5, -0.9]],
                [na, nb, nc, na, nb, nc], [[0, 1, 2], [3, 4, 5]])], camera=cam)
    # --- extreme coordinates
    write("extreme-large", (64, 64), ["ea", "cross", "coverage"],
          "window vertices near +-1e5 px (inside the 2^20 px guard band): the triangle covers "
          "the whole image;\nedge recurrences start ~1e5 rows above it.",
          [mesh([[-1.0e5, -1.2e5, 0.5], [2.0e5, 3.0, 0.5], [5.0, 2.5e5, 0.5]], [na, nb, nc],
                [[0, 1, 2]])])
    write("extreme-huge", (64, 64), ["cross"],
          "window vertices at +-1e7 px (beyond the guard band: clipped there): coverage agrees "
          "with lavapipe,\nshades finite and in range.",
          [mesh([[-1.0e7, -1.0e7, 0.5], [1.0e7, 10.0, 0.5], [7.0, 1.0e7, 0.5]], [na, nb, nc],
                [[0, 1, 2]])])
    for tag, s in (("world-large", 1.0e6), ("world-small", 1.0e-6)):
        camw = ['kind = "perspective"', "eye = [0.0, 0.0, %r]" % (3.0 * s),
                "target = [0.0, 0.0, 0.0]", "frustum = [%r, %r, %r, %r, %r, %r]" %
                (-0.5 * s, 0.5 * s, -0.5 * s, 0.5 * s, s, 10.0 * s)]
        write("extreme-" + tag, (96, 96), ["ea", "cross"],
              "a unit-shaped scene scaled by %g (camera and frustum scaled with it): "
              "the same image as at scale 1,\nwithin the tolerances." % s,
              [mesh([[-1.0 * s, -1.0 * s, 0.0], [1.0 * s, -0.8 * s, 0.0], [0.1 * s, 1.0 * s, 0.0]],
                    [na, nb, nc], [[0, 1, 2]])], camera=camw)
    write("extreme-tiny", (32, 32), ["cross-coverage", "coverage"],
          "a triangle 0.01 px across around the pixel centre (10.5, 10.5), and one of 1e-6 px "
          "(zero snapped area):\nat most one pixel covered, by the first. Snapping moves its vertices by up to 1/512 px, a fifth\nof its size, and lavapipe interpolates from the unsnapped positions (SPEC §1), so only coverage\nand finite, in-range shades are compared across backends.",
          [mesh([[10.495, 10.495, 0.5], [10.51, 10.497, 0.5], [10.5, 10.51, 0.5],
                 [20.5, 20.5, 0.5], [20.500001, 20.5, 0.5], [20.5, 20.500001, 0.5]],
                [na, nb, nc, na, nb, nc], [[0, 1, 2], [3, 4, 5]])])
    write("depth-tie", (64, 64), ["ea", "cross", "first-wins"],
          "two coplanar overlapping triangles at z = 0.5 with different normals: depth LESS keeps "
          "the first\non soft (first-wins check); the overlap carries SB_SKIP_DEPTH_TIE and is "
          "skipped against lavapipe.\nA third triangle 5e-5 closer (a near tie) wins on soft, "
          "and is skipped too.",
          [mesh([[2.0, 2.0, 0.5], [60.0, 4.0, 0.5], [6.0, 58.0, 0.5],
                 [10.0, 8.0, 0.5], [62.0, 40.0, 0.5], [12.0, 62.0, 0.5],
                 [30.0, 30.0, 0.49995], [62.0, 62.0, 0.49995], [20.0, 62.0, 0.49995]],
                [na, nb, nc, nc, na, nb, nb, nc, na], [[0, 1, 2], [3, 4, 5], [6, 7, 8]])])
    write("pixel-centre-row", (32, 32), ["ea", "cross", "coverage"],
          "vertices on pixel centres: the horizontal top edge on row 4.5 is covered (top edge), "
          "the bottom vertex row 12.5\nis not; the vertical left edge x = 4.5 is covered (left "
          "edge), pixel centres on the hypotenuse are not.",
          [mesh([[4.5, 4.5, 0.5], [20.5, 4.5, 0.5], [4.5, 12.5, 0.5],
                 [20.5, 14.5, 0.5], [28.5, 22.5, 0.5], [12.5, 22.5, 0.5]],
                [na, nb, nc, nc, na, nb], [[0, 1, 2], [3, 4, 5]])])
    # --- unusual input normals
    v, _ = wide(64, 64, n0, n0, n0)
    write("normals-nonunit-ref", (64, 64), ["ea", "cross"],
          "the reference for normals-nonunit: the same normals, unit length.",
          [mesh(v, [[0.0, 0.0, 1.0], [0.6, 0.0, 0.8], [0.0, 0.8, 0.6]], [[0, 1, 2]])])
    write("normals-nonunit", (64, 64), ["ea", "cross", "same-as=normals-nonunit-ref.toml"],
          "non-unit normals (length 5, 35, 1e-3) are normalized on load: bit-identical to "
          "normals-nonunit-ref.",
          [mesh(v, [[0.0, 0.0, 5.0], [21.0, 0.0, 28.0], [0.0, 0.0008, 0.0006]], [[0, 1, 2]])])
    write("normals-extreme-scale", (64, 64), ["ea", "cross", "same-as=normals-nonunit-ref.toml"],
          "finite non-zero normals whose squared length overflows or is tiny (1e200, 1e-30) "
          "are still directions:\nnormalized on load (SPEC §4 rejects only zero and non-finite).",
          [mesh(v, [[0.0, 0.0, 1e200], [6e199, 0.0, 8e199], [0.0, 8e-31, 6e-31]], [[0, 1, 2]])])
    # --- bad input: exit 2 with one line naming the file
    bad = os.path.join(HERE, "bad")
    tri = [[1.0, 1.0, 0.5], [30.0, 2.0, 0.5], [3.0, 30.0, 0.5]]
    good = [[0.0, 0.0, 1.0]] * 3

    def bad_scene(name, verts, normals, why):
        body = ("# bad input: %s\n# expect: shadebench render exits 2 with one line naming the file\n"
                'name = "bad-%s"\ncull = "none"\n\n[camera]\nkind = "screen"\n\n[light]\n'
                "direction = [0.0, 0.0, 1.0]\n\n[[mesh]]\nvertices = [%s]\nnormals = [%s]\n"
                "triangles = [[0, 1, 2]]\n" % (why, name, ", ".join(verts), ", ".join(normals)))
        with open(os.path.join(bad, name + ".toml"), "w") as f:
            f.write(body)

    fv = [fmt(p) for p in tri]
    fn = [fmt(p) for p in good]
    bad_scene("normal-zero", fv, [fn[0], "[0.0, 0.0, 0.0]", fn[2]], "a zero normal")
    bad_scene("normal-negzero", fv, [fn[0], "[-0.0, 0.0, -0.0]", fn[2]], "a zero normal written -0")
    bad_scene("normal-nan", fv, [fn[0], fn[1], "[0.0, nan, 1.0]"], "a NaN normal component")
    bad_scene("normal-inf", fv, ["[inf, 0.0, 1.0]", fn[1], fn[2]], "an infinite normal component")
    bad_scene("normal-neginf", fv, [fn[0], "[0.0, -inf, -inf]", fn[2]], "infinite normal components")
    bad_scene("vertex-nan", [fv[0], "[nan, 2.0, 0.5]", fv[2]], fn, "a NaN coordinate")
    bad_scene("vertex-inf", [fv[0], fv[1], "[3.0, inf, 0.5]"], fn, "an infinite coordinate")


if __name__ == "__main__":
    main()
