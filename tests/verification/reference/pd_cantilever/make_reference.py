#!/usr/bin/env python3
"""Converged 3D solid reference for the PD cantilever block (share/scenes/pd_cantilever.yaml).

The continuum problem behind the PD scene: a block x in [0, 10], y in [0, 40],
z in [0, 10] mm, E = 75000 MPa, nu = 0.2, clamped (u = 0) on the face y = 0,
loaded by 100 N in -z as a uniform body force b_z = -100 / (10 * 1 * 10)
= -1 N/mm^3 over the end slab y in [39, 40] (the PD scene spreads the force
volume-weighted over the particles of that slab).

CalculiX (ccx) with C3D20 elements (20-node serendipity hexahedra) on a
structured mesh written directly by this script (the block is a box: no mesher
needed).  Mesh planes at x = 5.5, z = 5.5, y = 39, 39.5, so the PD tip particle
(5.5, 39.5, 5.5) is a node and the loaded slab is a set of whole elements.
The body force is applied as gravity: *DENSITY 1 (t/mm^3 in the N-mm-s system)
and *DLOAD SLAB, GRAV, 1, 0, 0, -1 on the slab elements, i.e. rho g = 1 N/mm^3
in -z (CalculiX integrates the consistent body-force vector); the reaction
sum is checked against the load.  (*DLOAD ... BZ is not a body force in ccx
2.20: it is accepted without a message and the reaction does not match.)

Symmetry: geometry, clamp and load are symmetric about x = 5 (u_x = 0 there);
about z = 5 the load is antisymmetric (reflected problem = negated load), so
u_z(x, y, 10 - z) = u_z(x, y, z) and u_x = u_y = 0 on z = 5.  The default
ladder solves the quarter x, z in [5, 10] with those conditions and 1/4 of the
load; --full-check levels are also solved as full models (identical mirrored
meshes) and must agree.

Outputs per level: u at the tip probe, the mean u_z over the end face y = 40
(area-weighted, serendipity face shape functions), the mean u_z over the
loaded slab y in [39, 40] (volume-weighted, 3x3x3 Gauss) and u_z at the
particle positions of the PD grids with spacing 1 and 0.5 (slab means, for the
PD refinement study).  Refined until the tip u_z changes by less than --tol.

Standard library only; needs `ccx` on PATH (Debian package calculix-ccx).
Units: mm, N, MPa.

    python3 make_reference.py                 # default ladder, writes reference.json
    python3 make_reference.py --levels 1 2    # only these levels (no json unless --json)

Never run from ctest (the finest level takes about a minute on 2 cores).
"""

import argparse
import bisect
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
# Problem
# ----------------------------------------------------------------------------
BX, BY, BZ_ = 10.0, 40.0, 10.0          # block extents (x, y, z)
E, NU = 75000.0, 0.2
FORCE_Z = -100.0                         # total, N
SLAB = (39.0, 40.0)                      # loaded slab in y
BODY_FORCE_Z = FORCE_Z / (BX * (SLAB[1] - SLAB[0]) * BZ_)   # -1 N/mm^3
TIP = (5.5, 39.5, 5.5)

# ----------------------------------------------------------------------------
# Mesh ladder: level m has the element size h = 1/m across the section and at
# both ends of y in [0, 39] (geometric growth Y_GROWTH up to Y_HMAX_FACTOR*h in
# the middle), and h in the slab.  Segment boundaries are mesh planes.
# ----------------------------------------------------------------------------
Y_GROWTH, Y_HMAX_FACTOR = 1.25, 4.0
DEFAULT_LEVELS = [1, 2, 3]
FULL_CHECK_LEVELS = [1]
Y_STUDY_LEVEL = 2                        # also solved with uniform y layers (size h)


def divide(a, b, h):
    n = max(1, int(math.ceil((b - a) / h - 1e-9)))
    return [a + (b - a) * i / n for i in range(n + 1)]


def graded(a, b, h0, hmax, r):
    """Boundaries on [a, b]: size h0 at both ends, growth r, capped at hmax."""
    L = b - a
    half, s, h = [], 0.0, h0
    while s + h < L / 2 - 1e-9 and h < hmax:
        half.append(h)
        s += h
        h = min(h * r, hmax)
    rest = L / 2 - s
    n_mid = max(1, int(math.ceil(rest / hmax - 1e-9)))
    half += [rest / n_mid] * n_mid
    sizes = half + half[::-1]
    out = [a]
    for d in sizes:
        out.append(out[-1] + d)
    out[-1] = b
    return out


def axis(breaks, h):
    out = [breaks[0]]
    for a, b in zip(breaks, breaks[1:]):
        out += divide(a, b, h)[1:]
    return out


def mesh_lines(m, quarter, y_uniform=False):
    h = 1.0 / m
    xb = [5.0, 5.5, 10.0] if quarter else [0.0, 4.5, 5.0, 5.5, 10.0]
    xs = axis(xb, h)
    zs = axis(xb, h)                     # same breaks in z (z = 5.5 plane; 4.5, 5 mirror it)
    ys = divide(0.0, SLAB[0], h) if y_uniform else \
        graded(0.0, SLAB[0], h, Y_HMAX_FACTOR * h, Y_GROWTH)
    ys += axis([SLAB[0], 39.5, SLAB[1]], h)[1:]
    return xs, ys, zs


# ----------------------------------------------------------------------------
# Structured C3D20 mesh.  Nodes live on the doubled grid (corner and mid-edge
# positions); a doubled index triple with two or more odd entries is a face or
# body centre, which serendipity elements do not have.
# ----------------------------------------------------------------------------
CORNERS = [(-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1),
           (-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)]
# C3D20 node order: corners 1-8, then mid-edges 1-2, 2-3, 3-4, 4-1, 5-6, 6-7, 7-8, 8-5, 1-5, 2-6, 3-7, 4-8
EDGES = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
         (0, 4), (1, 5), (2, 6), (3, 7)]
LOCAL = CORNERS + [tuple((CORNERS[a][k] + CORNERS[b][k]) // 2 for k in range(3)) for a, b in EDGES]


def build_mesh(xs, ys, zs):
    def doubled(c):
        out = []
        for a, b in zip(c, c[1:]):
            out += [a, 0.5 * (a + b)]
        return out + [c[-1]]
    X2, Y2, Z2 = doubled(xs), doubled(ys), doubled(zs)
    ids, coords = {}, {}
    for k in range(len(Z2)):
        for j in range(len(Y2)):
            for i in range(len(X2)):
                if (i % 2) + (j % 2) + (k % 2) >= 2:
                    continue
                n = len(ids) + 1
                ids[(i, j, k)] = n
                coords[n] = (X2[i], Y2[j], Z2[k])
    elems = []        # (node ids, (ix, iy, iz))
    for c in range(len(zs) - 1):
        for b in range(len(ys) - 1):
            for a in range(len(xs) - 1):
                e = [ids[(2 * a + 1 + l[0], 2 * b + 1 + l[1], 2 * c + 1 + l[2])] for l in LOCAL]
                elems.append((e, (a, b, c)))
    return coords, elems


def shape20(xi, eta, zeta):
    N = []
    for (a, b, c) in LOCAL:
        if a and b and c:
            N.append(0.125 * (1 + a * xi) * (1 + b * eta) * (1 + c * zeta)
                     * (a * xi + b * eta + c * zeta - 2))
        elif a == 0:
            N.append(0.25 * (1 - xi * xi) * (1 + b * eta) * (1 + c * zeta))
        elif b == 0:
            N.append(0.25 * (1 + a * xi) * (1 - eta * eta) * (1 + c * zeta))
        else:
            N.append(0.25 * (1 + a * xi) * (1 + b * eta) * (1 - zeta * zeta))
    return N


GAUSS3 = [(-math.sqrt(0.6), 5.0 / 9), (0.0, 8.0 / 9), (math.sqrt(0.6), 5.0 / 9)]


class Field:
    """u on the structured mesh; interpolation with the C3D20 shape functions."""

    def __init__(self, xs, ys, zs, elems, disp):
        self.xs, self.ys, self.zs, self.disp = xs, ys, zs, disp
        self.by_index = {ijk: e for e, ijk in elems}

    def _cell(self, c, v):
        i = bisect.bisect_right(c, v) - 1
        return min(max(i, 0), len(c) - 2)

    def at(self, p):
        cs = (self.xs, self.ys, self.zs)
        idx = tuple(self._cell(cs[k], p[k]) for k in range(3))
        loc = [(2 * p[k] - cs[k][idx[k]] - cs[k][idx[k] + 1]) / (cs[k][idx[k] + 1] - cs[k][idx[k]])
               for k in range(3)]
        if any(abs(v) > 1 + 1e-9 for v in loc):
            raise RuntimeError("point %s outside the mesh" % (p,))
        N = shape20(*loc)
        e = self.by_index[idx]
        return tuple(sum(N[i] * self.disp[e[i]][k] for i in range(20)) for k in range(3))

    def face_mean_uz(self, y):
        """Area mean of u_z over the mesh plane y (an element face layer)."""
        j = self.ys.index(y)
        b, side = (j - 1, 1.0) if j > 0 else (0, -1.0)
        acc = area = 0.0
        for (a, b_, c), e in self.by_index.items():
            if b_ != b:
                continue
            dx = self.xs[a + 1] - self.xs[a]
            dz = self.zs[c + 1] - self.zs[c]
            for xi, wx in GAUSS3:
                for ze, wz in GAUSS3:
                    N = shape20(xi, side, ze)
                    w = wx * wz * dx * dz / 4
                    acc += w * sum(N[i] * self.disp[e[i]][2] for i in range(20))
                    area += w
        return acc / area

    def volume_mean_uz(self, y0, y1):
        acc = vol = 0.0
        for (a, b, c), e in self.by_index.items():
            if not (self.ys[b] >= y0 - 1e-9 and self.ys[b + 1] <= y1 + 1e-9):
                continue
            dv = ((self.xs[a + 1] - self.xs[a]) * (self.ys[b + 1] - self.ys[b])
                  * (self.zs[c + 1] - self.zs[c]) / 8)
            for xi, wx in GAUSS3:
                for et, wy in GAUSS3:
                    for ze, wz in GAUSS3:
                        N = shape20(xi, et, ze)
                        w = wx * wy * wz * dv
                        acc += w * sum(N[i] * self.disp[e[i]][2] for i in range(20))
                        vol += w
        return acc / vol


def particle_mean_uz(field, dx, quarter):
    """Mean u_z at the cell centres (PD particle positions, spacing dx) of the slab."""
    n = int(round(BX / dx))
    ny = int(round((SLAB[1] - SLAB[0]) / dx))
    pts = [((i + 0.5) * dx, SLAB[0] + (j + 0.5) * dx, (k + 0.5) * dx)
           for i in range(n) for j in range(ny) for k in range(n)]
    if quarter:  # u_z is symmetric about x = 5 and z = 5
        pts = [(x if x > 5 else 10 - x, y, z if z > 5 else 10 - z) for x, y, z in pts]
    return sum(field.at(p)[2] for p in pts) / len(pts)


# ----------------------------------------------------------------------------
# CalculiX
# ----------------------------------------------------------------------------
def nset(f, name, ids):
    f.write("*NSET, NSET=%s\n" % name)
    ids = sorted(ids)
    for i in range(0, len(ids), 12):
        f.write(", ".join(map(str, ids[i:i + 12])) + "\n")


def write_inp(path, coords, elems, ys, quarter):
    tol = 1e-9
    load_factor = 0.25 if quarter else 1.0
    with open(path, "w") as f:
        f.write("** PD cantilever block reference, generated by make_reference.py (%s)\n"
                % ("quarter model x, z in [5, 10]" if quarter else "full model"))
        f.write("*NODE, NSET=NALL\n")
        for n in sorted(coords):
            f.write("%d, %.12g, %.12g, %.12g\n" % ((n,) + coords[n]))
        f.write("*ELEMENT, TYPE=C3D20, ELSET=EALL\n")
        slab = []
        for i, (e, (a, b, c)) in enumerate(elems, 1):
            f.write("%d, %s,\n%s\n" % (i, ", ".join(map(str, e[:15])), ", ".join(map(str, e[15:]))))
            if ys[b] >= SLAB[0] - tol:
                slab.append(i)
        f.write("*ELSET, ELSET=SLAB\n")
        for i in range(0, len(slab), 12):
            f.write(", ".join(map(str, slab[i:i + 12])) + "\n")
        clamp = [n for n, X in coords.items() if abs(X[1]) < tol]
        nset(f, "CLAMP", clamp)
        allbc = set(clamp)
        if quarter:
            xsym = [n for n, X in coords.items() if abs(X[0] - 5) < tol]
            zanti = [n for n, X in coords.items() if abs(X[2] - 5) < tol]
            nset(f, "XSYM", xsym)
            nset(f, "ZANTI", zanti)
            allbc |= set(xsym) | set(zanti)
        nset(f, "ALLBC", allbc)
        nset(f, "OUT", [n for n, X in coords.items() if X[1] >= SLAB[0] - tol])
        f.write("*MATERIAL, NAME=MAT\n*ELASTIC\n%.17g, %.17g\n*DENSITY\n1.\n" % (E, NU))
        f.write("*SOLID SECTION, ELSET=EALL, MATERIAL=MAT\n")
        f.write("*BOUNDARY\nCLAMP, 1, 3, 0.\n")
        if quarter:
            f.write("XSYM, 1, 1, 0.\nZANTI, 1, 2, 0.\n")
        f.write("*STEP\n*STATIC, SOLVER=SPOOLES\n")
        f.write("*DLOAD\nSLAB, GRAV, %.17g, 0., 0., -1.\n" % abs(BODY_FORCE_Z))
        f.write("*NODE PRINT, NSET=OUT\nU\n")
        f.write("*NODE PRINT, NSET=CLAMP, TOTALS=ONLY\nRF\n")
        f.write("*NODE PRINT, NSET=ALLBC, TOTALS=ONLY\nRF\n")
        f.write("*END STEP\n")
    return len(slab), FORCE_Z * load_factor


def parse_dat(path):
    """Displacements and the RF totals per set."""
    disp, rf = {}, {}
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
            name = s.split("for set")[1].split()[0]
            i += 1
            while i < len(lines) and not lines[i].strip():
                i += 1
            rf[name] = tuple(float(v) for v in lines[i].split()[-3:])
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
        code = os.waitstatus_to_exitcode(status)
        wall = time.perf_counter() - t0
    txt = open(logp).read()
    if code != 0 or "*ERROR" in txt:
        raise RuntimeError("ccx failed in %s:\n%s" % (workdir, txt[-3000:]))
    m = re.search(r"number of equations\s+(\d+)", txt)
    return wall, ru.ru_maxrss / 1024.0, int(m.group(1)) if m else None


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
    return {"host": platform.node(), "cpu": cpu, "cores": os.cpu_count(), "memory": mem,
            "os": platform.platform(), "python": platform.python_version()}


def run_level(m, root, threads, quarter=True, y_uniform=False, keep=False):
    tag = "%s_L%g%s" % ("Q" if quarter else "F", m, "_yu" if y_uniform else "")
    wd = os.path.join(root, tag.replace(".", "p"))
    os.makedirs(wd, exist_ok=True)
    xs, ys, zs = mesh_lines(m, quarter, y_uniform)
    coords, elems = build_mesh(xs, ys, zs)
    n_slab, f_expected = write_inp(os.path.join(wd, "block.inp"), coords, elems, ys, quarter)
    wall, rss, neq = run_ccx(wd, "block", threads)
    disp, rf = parse_dat(os.path.join(wd, "block.dat"))
    # The clamp's z reaction balances the body force (checks the load); x and y reactions of
    # all constrained nodes sum to zero.  (ccx RF is the internal nodal force, so a set that
    # contains loaded nodes, e.g. symmetry-plane nodes of the slab, does not sum to the load.)
    rc, ra = rf.get("CLAMP"), rf.get("ALLBC")
    if rc is None or ra is None or abs(rc[2] + f_expected) > 1e-6 * abs(f_expected) \
            or abs(ra[0]) > 1e-6 or abs(ra[1]) > 1e-6:
        raise RuntimeError("reaction check failed: %s, expected clamp z %g" % (rf, -f_expected))
    if not keep:
        for fn in os.listdir(wd):
            if fn.endswith((".frd", ".sta", ".cvg", ".12d", ".inp")):
                os.remove(os.path.join(wd, fn))
    fld = Field(xs, ys, zs, elems, disp)
    tipnode = [n for n, X in coords.items()
               if max(abs(X[k] - TIP[k]) for k in range(3)) < 1e-9]
    if len(tipnode) != 1:
        raise RuntimeError("tip probe is not a node")
    u_tip = disp[tipnode[0]]
    u_int = fld.at(TIP)
    assert max(abs(u_tip[k] - u_int[k]) for k in range(3)) < 1e-12
    g = lambda v: float("%.9g" % v)
    return {
        "level": m, "h": 1.0 / m, "model": "quarter" if quarter else "full",
        "y_layers": "uniform" if y_uniform else "graded",
        "mesh_lines": [len(xs), len(ys), len(zs)],
        "nodes": len(coords), "elements": len(elems), "slab_elements": n_slab,
        "equations": neq,
        "clamp_reaction": rc, "expected_clamp_reaction_z": -f_expected,
        "all_constraints_reaction": ra,
        "ccx_wall_seconds": round(wall, 2), "ccx_max_rss_MiB": round(rss, 1), "threads": threads,
        "tip": {"ux": g(u_tip[0]), "uy": g(u_tip[1]), "uz": g(u_tip[2])},
        "end_face_mean_uz": g(fld.face_mean_uz(SLAB[1])),
        "slab_volume_mean_uz": g(fld.volume_mean_uz(*SLAB)),
        "slab_particle_mean_uz": {"dx_1": g(particle_mean_uz(fld, 1.0, quarter)),
                                  "dx_0.5": g(particle_mean_uz(fld, 0.5, quarter))},
    }


def table(rows):
    hdr = ("%5s %7s %8s %7s %8s %7s  %13s %13s %13s %13s"
           % ("level", "model", "nodes", "elems", "eqs", "ccx s", "u_z(tip)", "mean face",
              "mean slab", "u_y(tip)"))
    out = [hdr, "-" * len(hdr)]
    for r in rows:
        out.append("%5g %7s %8d %7d %8d %7.1f  %13.7e %13.7e %13.7e %13.7e"
                   % (r["level"], r["model"][0] + ("u" if r["y_layers"] == "uniform" else ""),
                      r["nodes"], r["elements"], r["equations"] or 0, r["ccx_wall_seconds"],
                      r["tip"]["uz"], r["end_face_mean_uz"], r["slab_volume_mean_uz"],
                      r["tip"]["uy"]))
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--levels", type=float, nargs="*", default=None)
    ap.add_argument("--full-check", type=float, nargs="*", default=None)
    ap.add_argument("--tol", type=float, default=0.002,
                    help="relative change of the tip u_z between the last two levels")
    ap.add_argument("--workdir", default="/tmp/pd_cantilever_ccx")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--json", default=None)
    ap.add_argument("--keep", action="store_true")
    a = ap.parse_args()
    if shutil.which("ccx") is None:
        sys.exit("ccx not found (apt-get install -y calculix-ccx)")
    default = a.levels is None
    levels = [int(v) if v == int(v) else v for v in (a.levels or DEFAULT_LEVELS)]
    full_check = a.full_check if a.full_check is not None else \
        (FULL_CHECK_LEVELS if default else [])
    json_path = a.json or (os.path.join(HERE, "reference.json") if default else None)
    t_start = time.perf_counter()
    rows, changes, converged = [], [], False
    for m in levels:
        r = run_level(m, a.workdir, a.threads, keep=a.keep)
        rows.append(r)
        print(table([r]).splitlines()[-1], flush=True)
        if len(rows) >= 2:
            ch = abs(rows[-1]["tip"]["uz"] / rows[-2]["tip"]["uz"] - 1)
            chs = abs(rows[-1]["slab_volume_mean_uz"] / rows[-2]["slab_volume_mean_uz"] - 1)
            changes.append({"from": rows[-2]["level"], "to": m, "rel_change_tip_uz": ch,
                            "rel_change_slab_mean_uz": chs})
            print("   relative change: tip u_z %.2e, slab mean %.2e" % (ch, chs), flush=True)
            converged = ch < a.tol
    print()
    print(table(rows))
    checks = []
    for m in full_check:
        rf = run_level(m, a.workdir, a.threads, quarter=False, keep=a.keep)
        rq = [r for r in rows if r["level"] == m][0]
        dev = max([abs(rf["tip"]["uz"] - rq["tip"]["uz"]),
                   abs(rf["end_face_mean_uz"] - rq["end_face_mean_uz"]),
                   abs(rf["slab_volume_mean_uz"] - rq["slab_volume_mean_uz"])])
        print(table([rf]).splitlines()[-1] + "\n   full vs quarter: max |difference| %.2e mm" % dev,
              flush=True)
        checks.append({"level": m, "full": rf, "max_abs_difference_mm": dev})
    ystudy = None
    if default:
        ry = run_level(Y_STUDY_LEVEL, a.workdir, a.threads, y_uniform=True, keep=a.keep)
        rq = [r for r in rows if r["level"] == Y_STUDY_LEVEL][0]
        ystudy = {"level": Y_STUDY_LEVEL, "uniform": ry,
                  "rel_difference_tip_uz": abs(ry["tip"]["uz"] / rq["tip"]["uz"] - 1)}
        print(table([ry]).splitlines()[-1] + "\n   uniform vs graded y layers: tip u_z %.2e"
              % ystudy["rel_difference_tip_uz"], flush=True)
    rich = None
    if len(rows) >= 3:
        (h3, f3), (h2, f2), (h1, f1) = [(r["h"], r["tip"]["uz"]) for r in rows[-3:]]
        if (f3 - f2) * (f2 - f1) > 0:
            # equal-ratio-free estimate: observed order from the fixed point (Celik et al. 2008)
            r21, r32 = h2 / h1, h3 / h2
            e21, e32 = f2 - f1, f3 - f2
            p = abs(math.log(abs(e32 / e21))) / math.log(r21)
            for _ in range(500):
                pn = abs(math.log(abs(e32 / e21)) + math.log((r21 ** p - 1) / (r32 ** p - 1))) \
                    / math.log(r21)
                if abs(pn - p) < 1e-13:
                    break
                p = pn
            rich = {"order": p, "extrapolated_tip_uz": (r21 ** p * f1 - f2) / (r21 ** p - 1),
                    "levels_used": [r["level"] for r in rows[-3:]]}
            print("Richardson (tip u_z): order %.2f, extrapolated %.7e"
                  % (p, rich["extrapolated_tip_uz"]))
    if not converged:
        print("WARNING: not converged to %g between the last two levels" % a.tol)
    if json_path:
        fin = rows[-1]
        ver, pkg = ccx_version()
        ref = {
            "problem": {
                "description": "continuum counterpart of share/scenes/pd_cantilever.yaml",
                "units": "mm, N, MPa",
                "block": {"x": [0, BX], "y": [0, BY], "z": [0, BZ_]},
                "clamp": "u = 0 on the face y = 0",
                "E": E, "nu": NU,
                "load": {"total_Fz": FORCE_Z, "type": "uniform body force over the slab",
                         "slab_y": list(SLAB), "b_z": BODY_FORCE_Z},
                "tip_probe": list(TIP),
            },
            "converged": converged, "tolerance": a.tol, "changes": changes,
            "reference": {"tip": fin["tip"], "end_face_mean_uz": fin["end_face_mean_uz"],
                          "slab_volume_mean_uz": fin["slab_volume_mean_uz"],
                          "slab_particle_mean_uz": fin["slab_particle_mean_uz"]},
            "reference_level": fin["level"],
            "richardson": rich,
            "sequence": rows,
            "full_model_checks": checks,
            "y_study": ystudy,
            "method": {
                "solver": "CalculiX ccx, *STATIC, SPOOLES direct solver",
                "element": "C3D20 (full integration)",
                "model": "quarter x, z in [5, 10]: u_x = 0 on x = 5 (symmetry), u_x = u_y = 0 "
                         "on z = 5 (antisymmetric load), load / 4; checked against full models",
                "mesh": "structured, written by the script; element size h = 1/level across "
                        "the section and in the slab, along y in [0, 39] h at both ends growing "
                        "by %g up to %g h; mesh planes x = 5.5, z = 5.5, y = 39, 39.5"
                        % (Y_GROWTH, Y_HMAX_FACTOR),
                "load": "*DENSITY 1 and *DLOAD SLAB, GRAV, %g, 0, 0, -1 (rho g = %g N/mm^3 on the "
                        "elements of y in [39, 40]); reaction sum checked"
                        % (abs(BODY_FORCE_Z), BODY_FORCE_Z),
                "means": "end face: area mean with 3x3 Gauss on the 8-node faces; slab: volume "
                         "mean with 3x3x3 Gauss; particle means: u_z interpolated with the "
                         "C3D20 shape functions at the cell centres of the PD grid in the slab",
            },
            "software": {"ccx": ver, "calculix_ccx_package": pkg},
            "machine": machine(),
            "total_wall_seconds": round(time.perf_counter() - t_start, 1),
            "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
            "script": "tests/verification/reference/pd_cantilever/make_reference.py",
        }
        with open(json_path, "w") as f:
            json.dump(ref, f, indent=2)
            f.write("\n")
        print("\nwrote", json_path)


if __name__ == "__main__":
    main()
