#!/usr/bin/env python3
"""Converged 3D solid reference for the seed-like I-beam (docs/seed_ibeam.md).

CalculiX (ccx) with C3D20 elements (20-node serendipity hexahedra) on a
structured mesh made by the gmsh command line (.geo: the I-section split into
rectangles, transfinite + recombined, extruded along y in graded layers,
Mesh.ElementOrder 2 + Mesh.SecondOrderIncomplete 1).  A sequence of uniformly
refined meshes is solved until u_z at the probes A and B changes by less than
--tol between the last two levels; reference.json gets the values, the
sequence and a Richardson estimate.

Standard library only; needs the executables `gmsh` and `ccx` on PATH.
Units: mm, N, MPa.

    python3 make_reference.py                  # default ladder, writes reference.json
    python3 make_reference.py --levels 1 2     # only these levels (no json unless --json)
    python3 make_reference.py --check-load     # load-vector self check on level 1 only

Never run from ctest: the finest level takes minutes on a 2-core machine.
"""

import argparse
import datetime
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))

# ----------------------------------------------------------------------------
# Problem (docs/seed_ibeam.md)
# ----------------------------------------------------------------------------
L = 1000.0
E = 75000.0
NU = 0.2
FORCE_Z = -30.0                      # total load, N, in -z
PATCH_X = (16.5, 20.5)
PATCH_Z = (20.5, 23.5)
PATCH_AREA = (PATCH_X[1] - PATCH_X[0]) * (PATCH_Z[1] - PATCH_Z[0])
TRACTION_Z = FORCE_Z / PATCH_AREA    # -2.5 N/mm^2 (tangential to the end face)

PROBES = {                            # name: (x, y, z)
    "A": (0.0, L, 0.0),               # centre of the end section (on the web)
    "B": (20.5, L, 23.5),             # flange tip corner, inside the loaded patch
    # extra probes, for the record (torsion/warping diagnostics)
    "C": (-20.5, L, 23.5),            # other top flange tip
    "D": (20.5, L, -23.5),            # bottom flange tip under B
    "E": (-20.5, L, -23.5),           # bottom flange tip under C
    "F": (0.0, L, 23.5),              # top of the web line, end section
    "M": (0.0, L / 2, 0.0),           # mid-span centre
}

# ----------------------------------------------------------------------------
# Mesh ladder.  Level m scales every element size by 1/m (section counts are
# ceil(m * base count); along y the layer sizes are h_end/m at both ends,
# growing geometrically with ratio GROWTH up to h_max/m).
# ----------------------------------------------------------------------------
BASE = {
    "n_t": 1.0,      # elements through the flange thickness (3 mm)
    "n_wh": 1.0,     # elements through half the web thickness (1.5 mm; web split at x = 0)
    "n_tip": 2.0,    # across the loaded flange tip x in [16.5, 20.5] (4 mm)
    "n_in": 4.0,     # across the flange x in [1.5, 16.5] (15 mm)
    "n_h": 4.0,      # over half the web height z in [0, 20.5] (web split at z = 0)
}
# Along y: layers of Y_H_END mm at y = 0 and y = L, growing geometrically by
# Y_GROWTH up to Y_H_MAX mm, all divided by the y level (default Y_LEVEL).
Y_H_END, Y_H_MAX, Y_GROWTH = 3.0, 24.0, 1.25
Y_LEVEL = 2.0
SECTION_KEYS = ("n_t", "n_wh", "n_tip", "n_in", "n_h")
DEFAULT_LEVELS = [1, 2, 3, 4, 5]
FULL_CHECK_LEVELS = [1, 2]          # also solved as full models (symmetry check)
Y_STUDY = (3, [1, 3, 4])            # section level, other y levels (y sensitivity)


def level_params(m, my=None):
    """Section counts ceil(m * BASE) and layer boundaries along y at y level
    my (default Y_LEVEL)."""
    my = Y_LEVEL if my is None else my
    p = {k: int(math.ceil(m * BASE[k] - 1e-9)) for k in SECTION_KEYS}
    p["h_end"] = Y_H_END / my
    p["h_max"] = Y_H_MAX / my
    p["y"] = y_layers(p["h_end"], p["h_max"], Y_GROWTH)
    return p


def y_layers(h0, hmax, r):
    """Layer boundaries on [0, L]: size h0 at both ends, geometric growth r,
    capped at hmax, uniform in the middle; symmetric about L/2."""
    half = []
    s, h = 0.0, h0
    while s + h < L / 2 - 1e-9 and h < hmax:
        half.append(h)
        s += h
        h = min(h * r, hmax)
    rest = L / 2 - s
    n_mid = max(1, int(math.ceil(rest / hmax - 1e-9)))
    half += [rest / n_mid] * n_mid
    sizes = half + half[::-1]
    ys = [0.0]
    for d in sizes:
        ys.append(ys[-1] + d)
    ys[-1] = L
    return ys


# ----------------------------------------------------------------------------
# gmsh .geo
# ----------------------------------------------------------------------------
def section_rectangles(p, quarter):
    """Rectangles (x0, x1, nx, z0, z1, nz) tiling the I-section, or its
    quarter x >= 0, z >= 0.  Lines at x = 0, +-1.5, +-16.5, +-20.5 and
    z = 0, +-20.5, +-23.5, so the patch edges, A and B are mesh lines/nodes."""
    fx = [(0.0, 1.5, p["n_wh"]), (1.5, 16.5, p["n_in"]), (16.5, 20.5, p["n_tip"])]
    fz = [(20.5, 23.5, p["n_t"])]
    wz = [(0.0, 20.5, p["n_h"])]
    if not quarter:
        fx = [(-b, -a, n) for (a, b, n) in fx[::-1]] + fx
        fz = [(-b, -a, n) for (a, b, n) in fz] + fz
        wz = [(-b, -a, n) for (a, b, n) in wz] + wz
    wx = [r for r in fx if abs(r[0]) <= 1.5 and abs(r[1]) <= 1.5]
    rects = []
    for (z0, z1, nz) in fz:
        for (x0, x1, nx) in fx:
            rects.append((x0, x1, nx, z0, z1, nz))
    for (z0, z1, nz) in wz:
        for (x0, x1, nx) in wx:
            rects.append((x0, x1, nx, z0, z1, nz))
    return rects


def write_geo(path, p, msh_name, quarter):
    pts, lines, out = {}, {}, []

    def pt(x, z):
        key = (round(x, 6), round(z, 6))
        if key not in pts:
            pts[key] = len(pts) + 1
            out.append("Point(%d) = {%.10g, 0, %.10g};" % (pts[key], x, z))
        return pts[key]

    def line(a, b, n):
        if (a, b) in lines:
            return lines[(a, b)]
        if (b, a) in lines:
            return -lines[(b, a)]
        t = len(lines) + 1
        lines[(a, b)] = t
        out.append("Line(%d) = {%d, %d};" % (t, a, b))
        out.append("Transfinite Curve{%d} = %d;" % (t, n + 1))
        return t

    surfs = []
    for i, (x0, x1, nx, z0, z1, nz) in enumerate(section_rectangles(p, quarter)):
        a, b, c, d = pt(x0, z0), pt(x1, z0), pt(x1, z1), pt(x0, z1)
        l1, l2, l3, l4 = line(a, b, nx), line(b, c, nz), line(c, d, nx), line(d, a, nz)
        s = i + 1
        # loop a->b->c->d in (x, z); its normal is -y, so the extrusion along
        # +y gives a hex whose bottom face is seen clockwise from +y: gmsh
        # reorients if needed, and the script checks every Jacobian anyway.
        out.append("Curve Loop(%d) = {%d, %d, %d, %d};" % (s, l1, l2, l3, l4))
        out.append("Plane Surface(%d) = {%d};" % (s, s))
        out.append("Transfinite Surface{%d} = {%d, %d, %d, %d};" % (s, a, b, c, d))
        out.append("Recombine Surface{%d};" % s)
        surfs.append(s)
    ys = p["y"]
    ones = ",".join(["1"] * (len(ys) - 1))
    hts = ",".join("%.12g" % (y / L) for y in ys[1:])
    out.append("Extrude {0, %g, 0} { Surface{%s}; Layers{ {%s}, {%s} }; Recombine; }"
               % (L, ",".join(map(str, surfs)), ones, hts))
    out.append("Physical Volume(1) = Volume{:};")
    out.append("Mesh.ElementOrder = 2;")
    out.append("Mesh.SecondOrderIncomplete = 1;")
    out.append("Mesh.MshFileVersion = 2.2;")
    out.append("Mesh.Binary = 0;")
    out.append("Mesh 3;")
    out.append('Save "%s";' % msh_name)
    with open(path, "w") as f:
        f.write("// generated by make_reference.py\nSetFactory(\"Built-in\");\n")
        f.write("\n".join(out) + "\n")


def read_msh2(path):
    nodes, hexes = {}, []
    with open(path) as f:
        it = iter(f)
        for ln in it:
            s = ln.strip()
            if s == "$Nodes":
                n = int(next(it))
                for _ in range(n):
                    w = next(it).split()
                    nodes[int(w[0])] = (float(w[1]), float(w[2]), float(w[3]))
            elif s == "$Elements":
                n = int(next(it))
                for _ in range(n):
                    w = next(it).split()
                    typ, ntag = int(w[1]), int(w[2])
                    if typ == 17:
                        hexes.append([int(v) for v in w[3 + ntag:]])
                    elif typ in (5, 12, 92, 93):
                        raise RuntimeError("unexpected hexahedron type %d" % typ)
    return nodes, hexes


# gmsh 20-node hexahedron edge order (0-based corners):
#  8:(0,1) 9:(0,3) 10:(0,4) 11:(1,2) 12:(1,5) 13:(2,3) 14:(2,6) 15:(3,7)
# 16:(4,5) 17:(4,7) 18:(5,6) 19:(6,7)
# Abaqus/CalculiX C3D20 edge order:
#  8:(0,1) 9:(1,2) 10:(2,3) 11:(3,0) 12:(4,5) 13:(5,6) 14:(6,7) 15:(7,4)
# 16:(0,4) 17:(1,5) 18:(2,6) 19:(3,7)
CCX_EDGES = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
             (0, 4), (1, 5), (2, 6), (3, 7)]
GMSH_TO_CCX = list(range(8)) + [8, 11, 13, 9, 16, 18, 19, 17, 10, 12, 14, 15]


def hex8_jacobians(X):
    """det J of the trilinear map at the 8 corners (sign check)."""
    signs = []
    nbr = {0: (1, 3, 4), 1: (2, 0, 5), 2: (3, 1, 6), 3: (0, 2, 7),
           4: (7, 5, 0), 5: (4, 6, 1), 6: (5, 7, 2), 7: (6, 4, 3)}
    for c, (a, b, d) in nbr.items():
        u = [X[a][k] - X[c][k] for k in range(3)]
        v = [X[b][k] - X[c][k] for k in range(3)]
        w = [X[d][k] - X[c][k] for k in range(3)]
        det = (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
               + u[2] * (v[0] * w[1] - v[1] * w[0]))
        signs.append(det)
    return signs


def to_ccx_elements(nodes, hexes):
    """Reorder gmsh hex20 to C3D20; verify mid-side nodes and orientation."""
    out, flipped = [], 0
    for g in hexes:
        e = [g[i] for i in GMSH_TO_CCX]
        X = [nodes[n] for n in e]
        dets = hex8_jacobians(X)
        if all(d < 0 for d in dets):
            # mirror: swap the two corner quads (0123 <-> 4567) and edges
            perm = [4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11, 16, 17, 18, 19]
            e = [e[i] for i in perm]
            X = [nodes[n] for n in e]
            dets = hex8_jacobians(X)
            flipped += 1
        if not all(d > 0 for d in dets):
            raise RuntimeError("element with mixed/zero Jacobian signs: %s" % g)
        for k, (a, b) in enumerate(CCX_EDGES):
            mid = [(X[a][i] + X[b][i]) / 2 for i in range(3)]
            if max(abs(mid[i] - X[8 + k][i]) for i in range(3)) > 1e-7:
                raise RuntimeError("mid-side node mismatch in element %s" % g)
        out.append(e)
    return out, flipped


# ----------------------------------------------------------------------------
# Consistent nodal forces of a uniform traction on 8-node serendipity faces
# ----------------------------------------------------------------------------
def serendipity8(xi, eta):
    """(xi_i, eta_i) -> N_i for the 8 nodes at (+-1|0, +-1|0)."""
    def N(a, b):
        if a != 0 and b != 0:
            return 0.25 * (1 + a * xi) * (1 + b * eta) * (a * xi + b * eta - 1)
        if a == 0:
            return 0.5 * (1 - xi * xi) * (1 + b * eta)
        return 0.5 * (1 + a * xi) * (1 - eta * eta)
    return N


GAUSS3 = [(-math.sqrt(0.6), 5.0 / 9), (0.0, 8.0 / 9), (math.sqrt(0.6), 5.0 / 9)]


def face_load(face_nodes, nodes, tz):
    """Consistent nodal z-forces of traction tz on an axis-aligned rectangular
    face (normal y) with 8 serendipity nodes; 3x3 Gauss quadrature (exact)."""
    xs = [nodes[n][0] for n in face_nodes]
    zs = [nodes[n][2] for n in face_nodes]
    x0, x1, z0, z1 = min(xs), max(xs), min(zs), max(zs)
    detj = (x1 - x0) * (z1 - z0) / 4.0
    f = {}
    for n in face_nodes:
        x, _, z = nodes[n]
        a = int(round((2 * x - x0 - x1) / (x1 - x0)))
        b = int(round((2 * z - z0 - z1) / (z1 - z0)))
        acc = 0.0
        for xi, wx in GAUSS3:
            for eta, wz in GAUSS3:
                acc += wx * wz * serendipity8(xi, eta)(a, b)
        f[n] = tz * acc * detj
    return f, (x1 - x0) * (z1 - z0)


def patch_loads(nodes, elems):
    tol = 1e-7
    def inpatch(n):
        x, y, z = nodes[n]
        return (abs(y - L) < tol and PATCH_X[0] - tol <= x <= PATCH_X[1] + tol
                and PATCH_Z[0] - tol <= z <= PATCH_Z[1] + tol)
    loads, area, nfaces = {}, 0.0, 0
    for e in elems:
        fn = [n for n in e if abs(nodes[n][1] - L) < tol]
        if len(fn) != 8 or not all(inpatch(n) for n in fn):
            continue
        f, a = face_load(fn, nodes, TRACTION_Z)
        for n, v in f.items():
            loads[n] = loads.get(n, 0.0) + v
        area += a
        nfaces += 1
    fz = sum(loads.values())
    mx = sum(v * nodes[n][0] for n, v in loads.items())   # sum F_z x
    mz = sum(v * nodes[n][2] for n, v in loads.items())   # sum F_z z
    cx, cz = sum(PATCH_X) / 2, sum(PATCH_Z) / 2
    check = {"faces": nfaces, "area": area, "sum_Fz": fz,
             "sum_Fz_x": mx, "expected_sum_Fz_x": FORCE_Z * cx,
             "sum_Fz_z": mz, "expected_sum_Fz_z": FORCE_Z * cz}
    if (abs(area - PATCH_AREA) > 1e-9 * PATCH_AREA or abs(fz - FORCE_Z) > 1e-9
            or abs(mx - FORCE_Z * cx) > 1e-8 or abs(mz - FORCE_Z * cz) > 1e-8):
        raise RuntimeError("load vector check failed: %s" % check)
    return loads, check


# ----------------------------------------------------------------------------
# Symmetry.  Geometry, material and clamp are symmetric about x = 0 and z = 0;
# the load f (in the quarter x > 0, z > 0) is the sum of four parts
# f_ab = (f + a Rx f + b Rz f + ab RxRz f) / 4, a, b = +-1, with Rx (Rz) the
# reflection flipping x (z) and the x (z) component.  The solution u_ab of
# f_ab has the same symmetry, so on the quarter it solves the quarter problem
# with the load f / 4 and, on x = 0: u_x = 0 (a = +1) or u_y = u_z = 0
# (a = -1); on z = 0: u_z = 0 (b = +1) or u_x = u_y = 0 (b = -1).
# With v_ab the quarter solution for the whole load f (v_ab = 4 u_ab):
#   u(Rx^i Rz^j X) = Rx^i Rz^j sum_ab a^i b^j v_ab(X) / 4,   X in the quarter.
# The discrete version holds exactly because the full mesh is the mirror image
# of the quarter mesh; make_reference.py checks it against full models.
# ----------------------------------------------------------------------------
CASES = {  # name: (a, b, fixed dofs on x = 0, fixed dofs on z = 0)
    "SS": (+1, +1, (1,), (3,)),
    "SA": (+1, -1, (1,), (1, 2)),
    "AS": (-1, +1, (2, 3), (3,)),
    "AA": (-1, -1, (2, 3), (1, 2)),
}


def quarter_rep(xyz):
    x, y, z = xyz
    return (abs(x), y, abs(z)), int(x < 0), int(z < 0)


def combine(vals, i, j):
    """vals: case -> (ux, uy, uz) at the representative node."""
    u = [0.0, 0.0, 0.0]
    for c, (a, b, _, _) in CASES.items():
        w = (a ** i) * (b ** j) / 4.0
        for k in range(3):
            u[k] += w * vals[c][k]
    if i:
        u[0] = -u[0]
    if j:
        u[2] = -u[2]
    return tuple(u)


# ----------------------------------------------------------------------------
# CalculiX
# ----------------------------------------------------------------------------
def find_node(nodes, xyz, tol=1e-6):
    for n, X in nodes.items():
        if max(abs(X[i] - xyz[i]) for i in range(3)) < tol:
            return n
    raise RuntimeError("probe %s is not a mesh node" % (xyz,))


def nset(f, name, ids):
    f.write("*NSET, NSET=%s\n" % name)
    ids = sorted(ids)
    for i in range(0, len(ids), 12):
        f.write(", ".join(map(str, ids[i:i + 12])) + "\n")


def write_inp(path, nodes, elems, loads, probe_nodes, eltype, case):
    """case None: full model; else a key of CASES (quarter model)."""
    tol = 1e-7
    used = sorted({n for e in elems for n in e})
    clamp = [n for n in used if abs(nodes[n][1]) < tol]
    xsym = [n for n in used if abs(nodes[n][0]) < tol] if case else []
    zsym = [n for n in used if abs(nodes[n][2]) < tol] if case else []
    allbc = set(clamp) | set(xsym) | set(zsym)
    with open(path, "w") as f:
        f.write("** I-beam reference, generated by make_reference.py (%s)\n"
                % ("full model" if case is None else "quarter model, case " + case))
        f.write("*NODE, NSET=NALL\n")
        for n in used:
            x, y, z = nodes[n]
            f.write("%d, %.12g, %.12g, %.12g\n" % (n, x, y, z))
        f.write("*ELEMENT, TYPE=%s, ELSET=EALL\n" % eltype)
        for i, e in enumerate(elems, 1):
            # 20 nodes: 15 on the first line, the rest on a continuation line
            f.write("%d, %s,\n%s\n" % (i, ", ".join(map(str, e[:15])),
                                       ", ".join(map(str, e[15:]))))
        nset(f, "CLAMP", clamp)
        if case:
            nset(f, "XSYM", xsym)
            nset(f, "ZSYM", zsym)
        nset(f, "ALLBC", allbc)
        f.write("*NSET, NSET=PROBES\n")
        f.write(", ".join(str(n) for n in sorted(set(probe_nodes.values()))) + "\n")
        f.write("*MATERIAL, NAME=MAT\n*ELASTIC\n%.17g, %.17g\n" % (E, NU))
        f.write("*SOLID SECTION, ELSET=EALL, MATERIAL=MAT\n")
        f.write("*BOUNDARY\nCLAMP, 1, 3, 0.\n")
        if case:
            _, _, dx, dz = CASES[case]
            for d in dx:
                f.write("XSYM, %d, %d, 0.\n" % (d, d))
            for d in dz:
                f.write("ZSYM, %d, %d, 0.\n" % (d, d))
        f.write("*STEP\n*STATIC, SOLVER=SPOOLES\n")
        f.write("*CLOAD\n")
        for n in sorted(loads):
            f.write("%d, 3, %.17g\n" % (n, loads[n]))
        f.write("*NODE PRINT, NSET=PROBES\nU\n")
        f.write("*NODE PRINT, NSET=ALLBC, TOTALS=ONLY\nRF\n")
        f.write("*END STEP\n")
    return len(clamp), len(allbc)


def parse_dat(path):
    disp, rf = {}, None
    with open(path) as f:
        lines = f.readlines()
    i = 0
    while i < len(lines):
        s = lines[i].strip()
        if s.startswith("displacements"):
            i += 1
            while i < len(lines) and not lines[i].strip():
                i += 1
            while i < len(lines) and lines[i].strip():
                w = lines[i].split()
                disp[int(w[0])] = tuple(float(v) for v in w[1:4])
                i += 1
            continue
        if s.startswith("total force"):
            i += 1
            while i < len(lines) and not lines[i].strip():
                i += 1
            rf = tuple(float(v) for v in lines[i].split()[-3:])
        i += 1
    return disp, rf


def run_ccx(workdir, job, threads):
    env = dict(os.environ)
    for k in ("OMP_NUM_THREADS", "CCX_NPROC_STIFFNESS", "CCX_NPROC_EQUATION_SOLVER",
              "CCX_NPROC_RESULTS"):
        env[k] = str(threads)
    env["OPENBLAS_NUM_THREADS"] = "1"
    logp = os.path.join(workdir, job + ".log")
    with open(logp, "w") as log:
        t0 = time.perf_counter()
        pr = subprocess.Popen(["ccx", "-i", job], cwd=workdir, env=env, stdout=log,
                              stderr=subprocess.STDOUT)
        _, status, ru = os.wait4(pr.pid, 0)
        pr.returncode = os.waitstatus_to_exitcode(status)
        wall = time.perf_counter() - t0
    txt = open(logp).read()
    if pr.returncode != 0 or "*ERROR" in txt:
        raise RuntimeError("ccx failed in %s:\n%s" % (workdir, txt[-3000:]))
    m = re.search(r"number of equations\s+(\d+)", txt)
    neq = int(m.group(1)) if m else None
    return wall, ru.ru_maxrss / 1024.0, neq   # MiB (Linux reports KiB)


def ccx_version():
    try:
        txt = subprocess.run(["ccx", "-v"], capture_output=True, text=True).stdout
        m = re.search(r"Version\s+(\S+)", txt)
        v = m.group(1) if m else txt.strip()
    except OSError:
        v = "unknown"
    try:
        pkg = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "calculix-ccx"],
                             capture_output=True, text=True).stdout.strip()
    except OSError:
        pkg = ""
    return v, pkg


def gmsh_version():
    try:
        r = subprocess.run(["gmsh", "--version"], capture_output=True, text=True)
        return (r.stdout + r.stderr).strip().splitlines()[-1]
    except OSError:
        return "unknown"


def machine():
    cpu, mem = "", ""
    try:
        for ln in open("/proc/cpuinfo"):
            if ln.startswith("model name"):
                cpu = ln.split(":", 1)[1].strip()
                break
        for ln in open("/proc/meminfo"):
            if ln.startswith("MemTotal"):
                mem = "%.1f GiB" % (int(ln.split()[1]) / 1024.0 ** 2)
    except OSError:
        pass
    return {"host": platform.node(), "cpu": cpu, "cores": os.cpu_count(),
            "memory": mem, "os": platform.platform(), "python": platform.python_version()}


def build_mesh(p, wd, quarter):
    write_geo(os.path.join(wd, "beam.geo"), p, "beam.msh", quarter)
    r = subprocess.run(["gmsh", "beam.geo", "-parse_and_exit", "-nt", "1"], cwd=wd,
                       capture_output=True, text=True)
    if r.returncode != 0 or not os.path.exists(os.path.join(wd, "beam.msh")):
        raise RuntimeError("gmsh failed:\n" + r.stdout[-2000:] + r.stderr[-2000:])
    nodes, hexes = read_msh2(os.path.join(wd, "beam.msh"))
    elems, flipped = to_ccx_elements(nodes, hexes)
    used = {n for e in elems for n in e}
    # a non-conforming extrusion would leave duplicate nodes (cracks)
    keys = {tuple(round(c, 6) for c in nodes[n]) for n in used}
    if len(keys) != len(used):
        raise RuntimeError("duplicate nodes in the mesh (%d coordinates, %d nodes)"
                           % (len(keys), len(used)))
    return nodes, elems, flipped


def run_level(m, root, threads, eltype="C3D20", quarter=True, my=None, keep=False):
    p = level_params(m, my)
    tag = ("%s_L%g_y%g" % ("Q" if quarter else "F", m,
                           Y_LEVEL if my is None else my)).replace(".", "p")
    if eltype != "C3D20":
        tag += "_" + eltype
    wd = os.path.join(root, tag)
    os.makedirs(wd, exist_ok=True)
    t0 = time.perf_counter()
    nodes, elems, flipped = build_mesh(p, wd, quarter)
    loads, check = patch_loads(nodes, elems)
    reps = {k: quarter_rep(xyz) if quarter else (xyz, 0, 0) for k, xyz in PROBES.items()}
    probe_nodes = {k: find_node(nodes, r[0]) for k, r in reps.items()}
    used = sorted({n for e in elems for n in e})
    if quarter:
        n_full = sum((2 if nodes[n][0] > 1e-7 else 1) * (2 if nodes[n][2] > 1e-7 else 1)
                     for n in used)
        e_full = 4 * len(elems)
    else:
        n_full, e_full = len(used), len(elems)
    nclamp_full = sum((2 if nodes[n][0] > 1e-7 else 1) * (2 if nodes[n][2] > 1e-7 else 1)
                      for n in used if abs(nodes[n][1]) < 1e-7) if quarter else \
        sum(1 for n in used if abs(nodes[n][1]) < 1e-7)
    t_mesh = time.perf_counter() - t0
    runs = {}
    for case in (list(CASES) if quarter else [None]):
        job = "beam" if case is None else "beam_" + case
        write_inp(os.path.join(wd, job + ".inp"), nodes, elems, loads, probe_nodes,
                  eltype, case)
        wall, rss, neq = run_ccx(wd, job, threads)
        disp, rf = parse_dat(os.path.join(wd, job + ".dat"))
        # all reactions (clamp and symmetry planes) balance the applied load
        if rf is None or abs(rf[2] + FORCE_Z) > 1e-6 * abs(FORCE_Z) \
                or abs(rf[0]) > 1e-5 or abs(rf[1]) > 1e-5:
            raise RuntimeError("reaction check failed (%s): %s" % (job, rf))
        runs[case or "full"] = {"wall": wall, "rss": rss, "equations": neq,
                                "reaction": rf, "disp": disp}
        if not keep:
            for fn in os.listdir(wd):
                if fn.startswith(job + ".") and fn.endswith((".frd", ".sta", ".cvg", ".12d")):
                    os.remove(os.path.join(wd, fn))
    if not keep and os.path.exists(os.path.join(wd, "beam.msh")):
        os.remove(os.path.join(wd, "beam.msh"))
    probes = {}
    for k, (xyz, i, j) in reps.items():
        n = probe_nodes[k]
        if quarter:
            u = combine({c: runs[c]["disp"][n] for c in CASES}, i, j)
        else:
            u = runs["full"]["disp"][n]
        # ccx prints 7 significant digits; keep 9 of the superposed values
        probes[k] = {"ux": float("%.9g" % u[0]), "uy": float("%.9g" % u[1]),
                     "uz": float("%.9g" % u[2])}
    return {
        "level": m, "y_level": Y_LEVEL if my is None else my, "element": eltype,
        "model": "quarter (4 symmetry cases)" if quarter else "full",
        "section": {k: p[k] for k in SECTION_KEYS},
        "section_quads": sum(r_[2] * r_[5] for r_ in section_rectangles(p, quarter)),
        "y_layers": len(p["y"]) - 1, "y_h_end": round(p["h_end"], 6),
        "y_h_max": round(max(b - a for a, b in zip(p["y"], p["y"][1:])), 6),
        "nodes": len(used), "elements": len(elems),
        "equations": max(r["equations"] for r in runs.values()),
        "full_nodes": n_full, "full_elements": e_full,
        "full_dofs": 3 * (n_full - nclamp_full),
        "loaded_faces": check["faces"], "loaded_nodes": len(loads), "load_check": check,
        "reactions": {c: r["reaction"] for c, r in runs.items()},
        "flipped_elements": flipped,
        "mesh_seconds": round(t_mesh, 2),
        "ccx_wall_seconds": round(sum(r["wall"] for r in runs.values()), 2),
        "ccx_wall_seconds_per_run": {c: round(r["wall"], 2) for c, r in runs.items()},
        "ccx_max_rss_MiB": round(max(r["rss"] for r in runs.values()), 1),
        "threads": threads,
        "probes": probes,
    }


# ----------------------------------------------------------------------------
# Richardson extrapolation (Celik et al. 2008, J. Fluids Eng. 130, 078001):
# three meshes, refinement ratios r21, r32 (not necessarily equal), observed
# order p from the fixed-point iteration; h is the section element size ~ 1/m.
# ----------------------------------------------------------------------------
def richardson(h, f):
    """h, f: coarse -> fine (3 values)."""
    h3, h2, h1 = h
    f3, f2, f1 = f
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    if e21 == 0 or e32 == 0 or e32 / e21 <= 0:
        return {"note": "oscillatory or exact convergence; no extrapolation",
                "e21": e21, "e32": e32}
    s = 1.0
    p = abs(math.log(abs(e32 / e21))) / math.log(r21)
    for _ in range(500):
        q = math.log((r21 ** p - s) / (r32 ** p - s))
        pn = abs(math.log(abs(e32 / e21)) + q) / math.log(r21)
        if abs(pn - p) < 1e-13:
            p = pn
            break
        p = pn
    fext = (r21 ** p * f1 - f2) / (r21 ** p - 1)
    gci = 1.25 * abs((f1 - f2) / f1) / (r21 ** p - 1)
    return {"order": p, "extrapolated": fext, "r21": r21, "r32": r32,
            "gci_fine": gci, "levels_used": None}


def table(rows):
    hdr = ("%5s %4s %8s %7s %8s %9s %8s %8s  %13s %13s %13s"
           % ("level", "y", "nodes", "elems", "eqs/run", "full DOFs", "ccx s", "RSS MiB",
              "u_z(A)", "u_z(B)", "u_x(B)"))
    out = [hdr, "-" * len(hdr)]
    for r in rows:
        pa, pb = r["probes"]["A"], r["probes"]["B"]
        out.append("%5g %4g %8d %7d %8d %9d %8.1f %8.0f  %13.7e %13.7e %13.7e"
                   % (r["level"], r["y_level"], r["nodes"], r["elements"], r["equations"],
                      r["full_dofs"], r["ccx_wall_seconds"], r["ccx_max_rss_MiB"],
                      pa["uz"], pb["uz"], pb["ux"]))
    return "\n".join(out)


def describe(m, my, quarter):
    p = level_params(m, my)
    return ("level %g (%s): section %s, %d layers along y (%.3g..%.3g mm)"
            % (m, "quarter" if quarter else "full", {k: p[k] for k in SECTION_KEYS},
               len(p["y"]) - 1, p["h_end"], max(b - a for a, b in zip(p["y"], p["y"][1:]))))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--levels", type=float, nargs="*", default=None,
                    help="section refinement levels m (default %s)" % DEFAULT_LEVELS)
    ap.add_argument("--y-level", type=float, default=None,
                    help="refinement level along y (default %g)" % Y_LEVEL)
    ap.add_argument("--full", action="store_true",
                    help="solve the full model instead of the four symmetry cases")
    ap.add_argument("--full-check", type=float, nargs="*", default=None,
                    help="levels also solved as full models, to check the symmetry "
                         "superposition (default %s with the default ladder)" % FULL_CHECK_LEVELS)
    ap.add_argument("--y-study", type=float, nargs="*", default=None,
                    help="section level followed by y levels for a y sensitivity study "
                         "(default with the default ladder: %g %s; give no value to skip)"
                         % (Y_STUDY[0], " ".join("%g" % v for v in Y_STUDY[1])))
    ap.add_argument("--tol", type=float, default=0.002,
                    help="convergence: relative change of u_z(A) and u_z(B) between the "
                         "last two levels (default 0.002)")
    ap.add_argument("--stop", action="store_true",
                    help="stop as soon as --tol is met (default: run the whole ladder)")
    ap.add_argument("--workdir", default="/tmp/ibeam_ccx")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--element", default="C3D20", choices=["C3D20", "C3D20R"])
    ap.add_argument("--json", default=None,
                    help="output json (default: reference.json next to this script, "
                         "only when the default ladder runs)")
    ap.add_argument("--keep", action="store_true", help="keep .frd and .msh files")
    ap.add_argument("--reanalyze", metavar="JSON", default=None,
                    help="recompute convergence, extrapolations and best estimate of an "
                         "existing reference.json without solving")
    ap.add_argument("--check-load", action="store_true",
                    help="print the face-load weights and the level-1 load check, and exit")
    a = ap.parse_args()
    if a.reanalyze:
        reanalyze(a.reanalyze, a.tol)
        return
    for exe in ("gmsh", "ccx"):
        if shutil.which(exe) is None:
            sys.exit("%s not found (apt-get install -y %s)"
                     % (exe, "calculix-ccx" if exe == "ccx" else "gmsh"))
    if a.check_load:
        check_load_only(a.workdir)
        return
    default = (a.levels is None and a.y_level is None and not a.full
               and a.element == "C3D20")
    levels = a.levels if a.levels else DEFAULT_LEVELS
    full_check = a.full_check if a.full_check is not None else \
        (FULL_CHECK_LEVELS if default else [])
    json_path = a.json or (os.path.join(HERE, "reference.json") if default else None)
    if a.y_study is None:
        y_study = Y_STUDY if default else None
    else:
        y_study = (a.y_study[0], a.y_study[1:]) if len(a.y_study) >= 2 else None
    quarter = not a.full
    os.makedirs(a.workdir, exist_ok=True)
    t_start = time.perf_counter()

    rows, converged, changes = [], False, []
    for m in levels:
        print(describe(m, a.y_level, not a.full), flush=True)
        r = run_level(m, a.workdir, a.threads, a.element, quarter, a.y_level, a.keep)
        rows.append(r)
        print(table([r]).splitlines()[-1], flush=True)
        if len(rows) >= 2:
            ch = {k: abs(rows[-1]["probes"][k]["uz"] / rows[-2]["probes"][k]["uz"] - 1)
                  for k in ("A", "B")}
            changes.append({"from": rows[-2]["level"], "to": m, "rel_change_uz_A": ch["A"],
                            "rel_change_uz_B": ch["B"]})
            print("   relative change of u_z: A %.2e, B %.2e" % (ch["A"], ch["B"]), flush=True)
            converged = max(ch.values()) < a.tol
            if converged and a.stop:
                break
    print()
    print(table(rows))

    checks = []
    for m in full_check:
        print(describe(m, a.y_level, False) + "  [full-model check]", flush=True)
        rf = run_level(m, a.workdir, a.threads, a.element, False, a.y_level, a.keep)
        same = [r for r in rows if r["level"] == m]
        rq = same[0] if same else run_level(m, a.workdir, a.threads, a.element, True,
                                             a.y_level, a.keep)
        dev = max(abs(rf["probes"][k][c] - rq["probes"][k][c])
                  for k in PROBES for c in ("ux", "uy", "uz"))
        print(table([rf, rq]).splitlines()[-2] + "\n" + table([rf, rq]).splitlines()[-1]
              + "\n   max |full - superposition| over all probes and components: %.2e mm"
              % dev, flush=True)
        checks.append({"level": m, "full": rf, "max_abs_difference_mm": dev})

    ystudy = []
    if y_study:
        ms, yls = y_study
        for yl in yls:
            print(describe(ms, yl, quarter) + "  [y sensitivity]", flush=True)
            ystudy.append(run_level(ms, a.workdir, a.threads, a.element, quarter, yl, a.keep))
        same = [r for r in rows if r["level"] == ms]
        ystudy += same
        ystudy.sort(key=lambda r: r["y_level"])
        print("\ny sensitivity at section level %g:" % ms)
        print(table(ystudy))
    meta = {"software": None, "machine": machine(),
            "total_wall_seconds": round(time.perf_counter() - t_start, 1)}
    ver, pkg = ccx_version()
    meta["software"] = {"ccx": ver, "calculix_ccx_package": pkg, "gmsh": gmsh_version()}
    meta["date"] = datetime.datetime.now().astimezone().isoformat(timespec="seconds")
    summarize(rows, checks, ystudy, a.tol, json_path, a.element, quarter,
              Y_LEVEL if a.y_level is None else a.y_level, meta)


def convergence(rows, tol):
    changes, converged = [], False
    for r0, r1 in zip(rows, rows[1:]):
        ch = {k: abs(r1["probes"][k]["uz"] / r0["probes"][k]["uz"] - 1) for k in ("A", "B")}
        changes.append({"from": r0["level"], "to": r1["level"], "rel_change_uz_A": ch["A"],
                        "rel_change_uz_B": ch["B"]})
        converged = max(ch.values()) < tol
    return changes, converged


def summarize(rows, checks, ystudy, tol, json_path, element, quarter, y_level, meta):
    """Extrapolations and reference.json from the solved levels."""
    changes, converged = convergence(rows, tol)
    rich = {}
    if len(rows) >= 3:
        h = [1.0 / r["level"] for r in rows[-3:]]
        print("\nRichardson extrapolation (last three levels, h ~ 1/level, observed order):")
        for k in PROBES:
            for c in ("uz", "ux", "uy"):
                v = richardson(h, [r["probes"][k][c] for r in rows[-3:]])
                v["levels_used"] = [r["level"] for r in rows[-3:]]
                rich["%s_%s" % (c, k)] = v
                if k in ("A", "B"):
                    if "extrapolated" in v:
                        print("  %-5s p = %5.2f  extrapolated %.7e  GCI_fine %.2e"
                              % ("%s(%s)" % (c, k), v["order"], v["extrapolated"], v["gci_fine"]))
                    else:
                        print("  %-5s %s" % ("%s(%s)" % (c, k), v["note"]))
    rich43 = {}
    if len(rows) >= 2:
        p43 = 4.0 / 3.0
        r = rows[-1]["level"] / rows[-2]["level"]
        print("\nTwo-level extrapolation with the order p = 4/3 of the re-entrant web-flange "
              "corners (levels %g, %g):" % (rows[-2]["level"], rows[-1]["level"]))
        for k in PROBES:
            for c in ("uz", "ux", "uy"):
                f1, f2 = rows[-1]["probes"][k][c], rows[-2]["probes"][k][c]
                rich43["%s_%s" % (c, k)] = (r ** p43 * f1 - f2) / (r ** p43 - 1)
        for k in ("A", "B"):
            print("  uz(%s) %.7e   ux(%s) %.7e" % (k, rich43["uz_" + k], k, rich43["ux_" + k]))
    # best estimate: section extrapolation (p = 4/3) plus the y correction of the
    # y study (finest y level minus the ladder's y level, at the study's section level)
    best = {}
    ycorr = {}
    ys = sorted(ystudy, key=lambda r: r["y_level"])
    base = [r for r in ys if r["y_level"] == y_level]
    if rich43:
        for k in PROBES:
            best[k] = {}
            for c in ("ux", "uy", "uz"):
                yc, ytail = 0.0, 0.0
                if base and ys[-1]["y_level"] > y_level:
                    yc = ys[-1]["probes"][k][c] - base[0]["probes"][k][c]
                    ytail = abs(ys[-1]["probes"][k][c] - ys[-2]["probes"][k][c])
                e43 = rich43["%s_%s" % (c, k)]
                ecel = rich.get("%s_%s" % (c, k), {}).get("extrapolated")
                unc = (abs(ecel - e43) if ecel is not None else abs(e43 - rows[-1]["probes"][k][c])) \
                    + ytail
                best[k][c] = float("%.8g" % (e43 + yc))
                best[k][c + "_uncertainty"] = float("%.2g" % unc)
                ycorr["%s_%s" % (c, k)] = yc
        print("\nBest estimate (p = 4/3 extrapolation + y correction), +- uncertainty:")
        for k in ("A", "B"):
            print("  u_z(%s) = %.7e +- %.1e   u_x(%s) = %.7e +- %.1e"
                  % (k, best[k]["uz"], best[k]["uz_uncertainty"], k, best[k]["ux"],
                     best[k]["ux_uncertainty"]))
    if not converged:
        print("WARNING: not converged to %g between the last two levels" % tol)
    if not json_path:
        return
    fin = rows[-1]
    ref = {
        "problem": {
            "description": "seed-like I-beam cantilever, docs/seed_ibeam.md",
            "units": "mm, N, MPa",
            "length": L, "clamp": "all displacements zero on y = 0",
            "section": {"flanges": "x in [-20.5, 20.5], z in +-[20.5, 23.5]",
                        "web": "x in [-1.5, 1.5], z in [-20.5, 20.5]", "area": 369.0},
            "E": E, "nu": NU,
            "load": {"total_Fz": FORCE_Z,
                     "type": "uniform tangential traction t_z on the end face y = L",
                     "patch_x": list(PATCH_X), "patch_z": list(PATCH_Z), "t_z": TRACTION_Z},
            "probes": {k: list(v) for k, v in PROBES.items()},
        },
        "converged": converged, "tolerance": tol, "changes": changes,
        "reference": {k: dict(fin["probes"][k]) for k in PROBES},
        "reference_level": fin["level"],
        "best_estimate": best,
        "notes": "reference = finest level solved (C3D20 converges from the stiff side); "
                 "best_estimate = two-level extrapolation of the last two levels with the "
                 "theoretical order 4/3 (re-entrant web-flange corners; observed order ~1.3-1.4) "
                 "plus the y correction of the y study; uncertainty = |three-level Richardson "
                 "(observed order) - p=4/3 extrapolation| + last y increment",
        "richardson": rich,
        "extrapolated_p4_3": rich43,
        "y_correction": ycorr,
        "sequence": rows,
        "full_model_checks": checks,
        "y_study": ystudy,
        "method": {
            "solver": "CalculiX ccx, *STATIC, SPOOLES direct solver",
            "element": element,
            "model": "quarter model x >= 0, z >= 0 solved for the four symmetric/"
                     "antisymmetric cases about x = 0 and z = 0 and superposed "
                     "(exact for this symmetric mesh; checked against full models)"
                     if quarter else "full model",
            "mesh": "gmsh built-in kernel: I-section tiled by transfinite rectangles "
                    "(lines x = 0, +-1.5, +-16.5, +-20.5; z = 0, +-20.5, +-23.5), recombined, "
                    "extruded along y in graded layers; Mesh.ElementOrder 2, "
                    "SecondOrderIncomplete 1 (hex20), reordered to C3D20",
            "section_counts": "ceil(level * base), base %s" % BASE,
            "y_layers": "%g mm at y = 0 and y = L, growth %g, max %g mm, all divided by the "
                        "y level %g" % (Y_H_END, Y_GROWTH, Y_H_MAX, y_level),
            "load": "consistent nodal forces (*CLOAD) of the 8-node end faces in the patch, "
                    "3x3 Gauss integration of the serendipity shape functions "
                    "(corner -1/12, mid-side +1/3 of the face force); sum and moments checked",
        },
        "software": meta["software"],
        "machine": meta["machine"],
        "total_wall_seconds": meta["total_wall_seconds"],
        "date": meta["date"],
        "script": "tests/verification/reference/ibeam_ccx/make_reference.py",
    }
    with open(json_path, "w") as f:
        json.dump(ref, f, indent=2)
        f.write("\n")
    print("\nwrote", json_path)


def reanalyze(path, tol):
    """Recompute the summaries of an existing reference.json (no solves)."""
    d = json.load(open(path))
    rows = d["sequence"]
    print(table(rows))
    if d.get("y_study"):
        print("\ny sensitivity:")
        print(table(sorted(d["y_study"], key=lambda r: r["y_level"])))
    for c in d.get("full_model_checks", []):
        print("full-model check level %g: max |full - superposition| %.2e mm"
              % (c["level"], c.get("max_abs_difference_mm", c.get("max_abs_difference", 0))))
    m = re.search(r"y level ([0-9.]+)", d["method"]["y_layers"])
    summarize(rows, d.get("full_model_checks", []), d.get("y_study", []), tol, path,
              d["method"]["element"], rows[0]["model"].startswith("quarter"),
              float(m.group(1)), {k: d[k] for k in ("software", "machine",
                                                  "total_wall_seconds", "date")})


def check_load_only(root):
    """Print the face-load weights and the load checks for level 1."""
    nodes = {i + 1: (x, L, z) for i, (x, z) in enumerate(
        [(-1, -1), (1, -1), (1, 1), (-1, 1), (0, -1), (1, 0), (0, 1), (-1, 0)])}
    f, a = face_load(list(nodes), nodes, 1.0)
    print("consistent forces on a 2 x 2 face (area %g) under unit traction:" % a)
    for n in nodes:
        print("  node at (%2g, %2g): %+.15f  (fraction %+.15f)"
              % (nodes[n][0], nodes[n][2], f[n], f[n] / a))
    for quarter in (False, True):
        wd = os.path.join(root, "check_load_" + ("Q" if quarter else "F"))
        os.makedirs(wd, exist_ok=True)
        nodes, elems, _ = build_mesh(level_params(1), wd, quarter)
        _, check = patch_loads(nodes, elems)
        print(("quarter" if quarter else "full") + " mesh, level 1:", json.dumps(check))


if __name__ == "__main__":
    main()
