#!/usr/bin/env python3
"""Natural frequencies of the seed-like I-beam cantilever: converged 3D solid
reference with CalculiX (ccx, *FREQUENCY) on C3D20 meshes made by gmsh.

The meshes are those of ../ibeam_ccx/make_reference.py (the static
reference); that script is imported as a module and its mesh functions are
reused unchanged.  The quarter x >= 0, z >= 0 is solved once for each of the
four symmetry classes (symmetric/antisymmetric about x = 0 and z = 0); the
union of the four spectra is the spectrum of the full beam.  Each mode is
classified from its shape (bending in x, bending in z, torsion, axial, other)
and numbered within its family.  A ladder of meshes refined in the section and
along y gives the convergence and a Richardson estimate.

Standard library only; needs the executables `gmsh` and `ccx` on PATH.
Units: mm, N, MPa, s, mass in tonnes (density 2.7e-9 t/mm^3): frequencies in Hz.

    python3 make_reference.py                    # default ladder, writes reference.json
    python3 make_reference.py --levels 1 2       # other levels (no json unless --json)
    python3 make_reference.py --modes 20         # eigenvalues per symmetry class (default 12)
    python3 make_reference.py --reanalyze reference.json   # summaries only, no solves

Never run from ctest: the default ladder takes about an hour on one core.
"""

import argparse
import datetime
import importlib.util
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
STATIC_SCRIPT = os.path.join(os.path.dirname(HERE), "ibeam_ccx", "make_reference.py")


def _load_static():
    """Import ../ibeam_ccx/make_reference.py (mesh, ccx helpers) as a module."""
    spec = importlib.util.spec_from_file_location("ibeam_ccx_static", STATIC_SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


S = _load_static()

# ----------------------------------------------------------------------------
# Problem
# ----------------------------------------------------------------------------
L, E, NU = S.L, S.E, S.NU            # 1000 mm, 75000 MPa, 0.2
RHO = 2.7e-9                          # t/mm^3
G = E / (2 * (1 + NU))
AREA = 369.0
I_ZZ = 2 * 41.0 * (23.5 ** 3 - 20.5 ** 3) / 3 + 3.0 * 41.0 ** 3 / 12   # int z^2 dA (strong)
I_XX = 2 * 3.0 * 41.0 ** 3 / 12 + 41.0 * 3.0 ** 3 / 12                 # int x^2 dA (weak)
I_P = I_ZZ + I_XX
J_THIN = 2 * 41.0 * 3.0 ** 3 / 3 + 41.0 * 3.0 ** 3 / 3                 # sum b t^3 / 3
I_W = (3.0 * 41.0 ** 3 / 12) * 44.0 ** 2 / 2                           # I_f h^2 / 2
MASS_Q = RHO * AREA * L / 4          # quarter mass, t
POLAR_Q = RHO * I_P * L / 4          # quarter mass moment about the y axis, t mm^2

# ----------------------------------------------------------------------------
# Symmetry classes.  S.CASES gives, for (a, b) = (+-1, +-1), the dofs fixed on
# x = 0 and z = 0: symmetric about x = 0 (a = +1): u_x = 0; antisymmetric:
# u_y = u_z = 0; symmetric about z = 0 (b = +1): u_z = 0; antisymmetric:
# u_x = u_y = 0.  The beam families of each class:
# ----------------------------------------------------------------------------
CLASS_FAMILY = {"SS": "axial", "SA": "bending_z", "AS": "bending_x", "AA": "torsion"}
# effective modal mass of each class: (direction, column of the ccx table)
MEFF_DIR = {"SS": ("y", 1), "SA": ("z", 2), "AS": ("x", 0), "AA": ("rotation about y", 4)}
FAMILY_ORDER = ("bending_x", "bending_z", "torsion", "axial", "other")
FAMILY_TEXT = {"bending_x": "bending in x (weak axis, lateral)",
               "bending_z": "bending in z (strong axis, vertical)",
               "torsion": "torsion", "axial": "axial", "other": "other/local"}

# Section sample points (x, z) of the quarter, on every node plane y > 0: web
# centre line and faces, web/flange junction, flange middle, flange tips.
SAMPLE_XZ = [(0.0, 0.0), (1.5, 0.0), (0.0, 10.25), (1.5, 10.25), (0.0, 20.5), (1.5, 20.5),
             (0.0, 23.5), (1.5, 23.5), (9.0, 20.5), (9.0, 23.5), (16.5, 20.5), (16.5, 23.5),
             (20.5, 20.5), (20.5, 23.5)]
BEAM_FRACTION_MIN = 0.9      # global (beam) mode if the beam kinematics explain >= 90 %

DEFAULT_LEVELS = [1, 2, 3, 4]
DEFAULT_MODES = 12           # eigenvalues per symmetry class
DEFAULT_REPORT = 12          # at least this many full-beam modes must be complete
FULL_CHECK_LEVELS = [1]      # also solved as full models (symmetry check)
TOL = 1e-3                   # convergence: relative change between the two finest levels


# ----------------------------------------------------------------------------
# Beam theory (sanity values for the README; not used for the reference)
# ----------------------------------------------------------------------------
def bisect(fun, a, b, it=200):
    fa = fun(a)
    for _ in range(it):
        c = 0.5 * (a + b)
        fc = fun(c)
        if (fc < 0) == (fa < 0):
            a, fa = c, fc
        else:
            b = c
    return 0.5 * (a + b)


def roots(fun, x0, x1, n, steps=20000):
    out, xs = [], [x0 + (x1 - x0) * i / steps for i in range(steps + 1)]
    for a, b in zip(xs, xs[1:]):
        if len(out) == n:
            break
        fa, fb = fun(a), fun(b)
        if fa == 0 or (fa < 0) != (fb < 0):
            r = bisect(fun, a, b)
            if abs(fun(r)) < 1e-6 * (abs(fa) + abs(fb)):   # a sign change, not a pole
                out.append(r)
    return out


def beam_theory(n=4):
    """Euler-Bernoulli cantilever bending, axial rod, and Vlasov torsion
    (warping restrained at the clamp, free at the tip; no rotary/warping
    inertia)."""
    bl = roots(lambda x: math.cos(x) * math.cosh(x) + 1, 0.5, 4 * n + 2, n)
    eb = lambda I: [(b / L) ** 2 * math.sqrt(E * I / (RHO * AREA)) / (2 * math.pi) for b in bl]
    axial = [(2 * k - 1) / (4 * L) * math.sqrt(E / RHO) for k in range(1, n + 1)]
    gj, ew, rip = G * J_THIN, E * I_W, RHO * I_P
    stv = [(2 * k - 1) / (4 * L) * math.sqrt(gj / rip) for k in range(1, n + 1)]

    def det(f):
        w2 = (2 * math.pi * f) ** 2 * rip
        d = math.sqrt(gj ** 2 + 4 * ew * w2)
        a = math.sqrt((gj + d) / (2 * ew))       # theta ~ cosh, sinh(a y)
        b = math.sqrt((d - gj) / (2 * ew))       # theta ~ cos, sin(b y)
        # theta = A (cosh a y - cos b y) + B (sinh a y - (a/b) sin b y) meets
        # theta(0) = theta'(0) = 0; at L: theta'' = 0, GJ theta' - EIw theta''' = 0
        ch, sh, c, s = math.cosh(a * L), math.sinh(a * L), math.cos(b * L), math.sin(b * L)
        m11 = a * a * ch + b * b * c
        m12 = a * a * sh + a * b * s
        t1 = lambda p, q: gj * p - ew * q
        m21 = t1(a * sh + b * s, a ** 3 * sh - b ** 3 * s)
        m22 = t1(a * ch - a * c, a ** 3 * ch + a * b * b * c)
        return (m11 * m22 - m12 * m21) / (ch * ch)
    vlasov = roots(det, 1.0, 4 * stv[-1], n)
    return {"euler_bernoulli_bending_x_Hz": eb(I_XX), "euler_bernoulli_bending_z_Hz": eb(I_ZZ),
            "rod_axial_Hz": axial, "saint_venant_torsion_Hz": stv, "vlasov_torsion_Hz": vlasov,
            "I_zz_strong": I_ZZ, "I_xx_weak": I_XX, "J_thin_walled": J_THIN, "I_w": I_W,
            "note": "thin-walled estimates; J and I_w from the centre-line formulas"}


# ----------------------------------------------------------------------------
# Mesh (reused from the static reference)
# ----------------------------------------------------------------------------
def mesh_params(m, my):
    return S.level_params(m, my)


def sample_nodes(nodes, used):
    """(x, z) key -> node ids sorted by y (y > 0), for the nearest existing
    section coordinates of SAMPLE_XZ."""
    by_xz = {}
    for n in used:
        x, y, z = nodes[n]
        by_xz.setdefault((round(x, 6), round(z, 6)), []).append(n)
    out = {}
    for (xs, zs) in SAMPLE_XZ:
        key = min(by_xz, key=lambda k: (k[0] - xs) ** 2 + (k[1] - zs) ** 2)
        ids = sorted((n for n in by_xz[key] if nodes[n][1] > 1e-7), key=lambda n: nodes[n][1])
        out[key] = ids
    return out


# ----------------------------------------------------------------------------
# CalculiX
# ----------------------------------------------------------------------------
def write_inp(path, nodes, elems, used, sample, case, nmodes, eltype):
    """case: a key of S.CASES (quarter model) or None (full model)."""
    tol = 1e-7
    clamp = [n for n in used if abs(nodes[n][1]) < tol]
    xsym = [n for n in used if abs(nodes[n][0]) < tol]
    zsym = [n for n in used if abs(nodes[n][2]) < tol]
    with open(path, "w") as f:
        f.write("** I-beam modal reference, generated by make_reference.py (%s)\n"
                % ("full model" if case is None else "quarter model, symmetry class " + case))
        f.write("*NODE, NSET=NALL\n")
        for n in used:
            x, y, z = nodes[n]
            f.write("%d, %.12g, %.12g, %.12g\n" % (n, x, y, z))
        f.write("*ELEMENT, TYPE=%s, ELSET=EALL\n" % eltype)
        for i, e in enumerate(elems, 1):
            f.write("%d, %s,\n%s\n" % (i, ", ".join(map(str, e[:15])),
                                       ", ".join(map(str, e[15:]))))
        S.nset(f, "CLAMP", clamp)
        if case:
            S.nset(f, "XSYM", xsym)
            S.nset(f, "ZSYM", zsym)
        if sample:
            S.nset(f, "SAMPLE", {n for ids in sample.values() for n in ids})
        f.write("*MATERIAL, NAME=MAT\n*ELASTIC\n%.17g, %.17g\n*DENSITY\n%.12g\n"
                % (E, NU, RHO))
        f.write("*SOLID SECTION, ELSET=EALL, MATERIAL=MAT\n")
        f.write("*BOUNDARY\nCLAMP, 1, 3, 0.\n")
        if case:
            _, _, dx, dz = S.CASES[case]
            for d in dx:
                f.write("XSYM, %d, %d, 0.\n" % (d, d))
            for d in dz:
                f.write("ZSYM, %d, %d, 0.\n" % (d, d))
        # lowest eigenvalues (shift 0), SPOOLES shift-invert + ARPACK Lanczos
        f.write("*STEP\n*FREQUENCY, SOLVER=SPOOLES\n%d\n" % nmodes)
        if sample:
            f.write("*NODE PRINT, NSET=SAMPLE\nU\n")
        f.write("*END STEP\n")


def run_ccx(workdir, job, threads):
    env = dict(os.environ)
    for k in ("OMP_NUM_THREADS", "CCX_NPROC_STIFFNESS", "CCX_NPROC_EQUATION_SOLVER",
              "CCX_NPROC_RESULTS"):
        env[k] = str(threads)
    env["OPENBLAS_NUM_THREADS"] = "1"
    logp = os.path.join(workdir, job + ".log")
    with open(logp, "w") as log:
        t0 = time.perf_counter()
        pr = subprocess.Popen(["nice", "-n", "19", "ccx", "-i", job], cwd=workdir, env=env,
                              stdout=log, stderr=subprocess.STDOUT)
        _, status, ru = os.wait4(pr.pid, 0)
        rc = os.waitstatus_to_exitcode(status)
        wall = time.perf_counter() - t0
    txt = open(logp).read()
    if rc != 0 or "*ERROR" in txt:
        raise RuntimeError("ccx failed in %s:\n%s" % (workdir, txt[-3000:]))
    m = re.search(r"number of equations\s+(\d+)", txt)
    return wall, ru.ru_maxrss / 1024.0, (int(m.group(1)) if m else None)


def parse_frequency_dat(path):
    """Eigenvalue table, effective modal masses and the mode shapes at the
    printed nodes of a ccx *FREQUENCY .dat file."""
    with open(path) as f:
        lines = f.readlines()
    eig, meff, shapes = {}, {}, {}
    i, section, mode = 0, None, None
    num = re.compile(r"^\s*(\d+)((\s+[-+0-9.E]+)+)\s*$")
    while i < len(lines):
        s = lines[i].strip()
        if s.startswith("E I G E N V A L U E   O U T P U T"):
            section = "eig"
        elif s.startswith("P A R T I C I P A T I O N"):
            section = "part"
        elif s.startswith("E F F E C T I V E   M O D A L"):
            section = "meff"
        elif s.startswith("T O T A L   E F F E C T I V E"):
            section = None
        elif s.startswith("E I G E N V A L U E    N U M B E R"):
            mode = int(s.split()[-1])
            section = None
        elif s.startswith("displacements") and mode is not None:
            i += 1
            while i < len(lines) and not lines[i].strip():
                i += 1
            d = {}
            while i < len(lines) and lines[i].strip():
                w = lines[i].split()
                d[int(w[0])] = tuple(float(v) for v in w[1:4])
                i += 1
            shapes[mode] = d
            continue
        elif section in ("eig", "meff"):
            m = num.match(lines[i])
            if m:
                w = lines[i].split()
                if section == "eig" and len(w) == 5:
                    eig[int(w[0])] = {"eigenvalue": float(w[1]), "freq_Hz": float(w[3]),
                                      "imag": float(w[4])}
                elif section == "meff" and len(w) == 7:
                    meff[int(w[0])] = [float(v) for v in w[1:]]
        i += 1
    return eig, meff, shapes


# ----------------------------------------------------------------------------
# Mode classification from the sampled shape
# ----------------------------------------------------------------------------
def beam_kinematics(case, shape, nodes, sample):
    """Least-squares fit of the class's beam kinematics, plane by plane, to the
    sampled mode shape.  Returns (fraction of |u|^2 explained, principal beam
    quantity along y as [(y, q)]).
      SS (axial):     u_y = W
      SA (bending z): u_z = V_z,  u_y = -z phi
      AS (bending x): u_x = V_x,  u_y = -x psi
      AA (torsion):   u_x = -z theta, u_z = x theta, u_y = x z omega (warping)
    The basis vectors of a plane act on different components, so the fit is a
    sum of one-dimensional projections."""
    planes = {}
    for key, ids in sample.items():
        for n in ids:
            planes.setdefault(round(nodes[n][1], 6), []).append(n)
    tot, fit, q = 0.0, 0.0, []
    for y in sorted(planes):
        pts = [(nodes[n], shape[n]) for n in planes[y] if n in shape]
        tot += sum(u[0] ** 2 + u[1] ** 2 + u[2] ** 2 for _, u in pts)
        if case == "SS":
            basis = [[((0.0, 1.0, 0.0)) for _ in pts]]
        elif case == "SA":
            basis = [[(0.0, 0.0, 1.0) for _ in pts], [(0.0, -X[2], 0.0) for X, _ in pts]]
        elif case == "AS":
            basis = [[(1.0, 0.0, 0.0) for _ in pts], [(0.0, -X[0], 0.0) for X, _ in pts]]
        else:
            basis = [[(-X[2], 0.0, X[0]) for X, _ in pts], [(0.0, X[0] * X[2], 0.0) for X, _ in pts]]
        coefs = []
        for b in basis:
            bb = sum(v[0] ** 2 + v[1] ** 2 + v[2] ** 2 for v in b)
            bu = sum(v[0] * u[0] + v[1] * u[1] + v[2] * u[2] for v, (_, u) in zip(b, pts))
            c = bu / bb if bb > 0 else 0.0
            fit += c * c * bb
            coefs.append(c)
        q.append((y, coefs[0]))
    return (fit / tot if tot > 0 else 0.0), q


def sign_changes(q):
    vmax = max(abs(v) for _, v in q)
    signs = [1 if v > 0 else -1 for _, v in q if abs(v) > 1e-3 * vmax]
    return sum(1 for a, b in zip(signs, signs[1:]) if a != b)


def classify(case, modes):
    """modes: list of dicts (one class, frequency order) with 'beam_fraction'
    and 'nodal_points'; sets 'family' and 'order'."""
    count = {}
    for md in modes:
        fam = CLASS_FAMILY[case] if md["beam_fraction"] >= BEAM_FRACTION_MIN else "other"
        md["family"] = fam
        key = fam if fam != "other" else "other_" + case
        count[key] = count.get(key, 0) + 1
        md["order"] = count[key]
        md["key"] = "%s_%d" % (fam if fam != "other" else "other_" + case, md["order"])
        # for beam modes the number of sign changes of the principal beam
        # quantity along y is order - 1 (cantilever); record any mismatch
        md["order_consistent"] = (fam == "other") or (md["nodal_points"] == md["order"] - 1)


# ----------------------------------------------------------------------------
# One mesh level
# ----------------------------------------------------------------------------
def run_level(m, my, root, threads, nmodes, classes, eltype="C3D20", keep=False):
    p = mesh_params(m, my)
    tag = ("L%g_y%g" % (m, my)).replace(".", "p")
    wd = os.path.join(root, tag)
    os.makedirs(wd, exist_ok=True)
    t0 = time.perf_counter()
    nodes, elems, flipped = S.build_mesh(p, wd, True)
    used = sorted({n for e in elems for n in e})
    sample = sample_nodes(nodes, used)
    mult = lambda n: (2 if nodes[n][0] > 1e-7 else 1) * (2 if nodes[n][2] > 1e-7 else 1)
    n_full = sum(mult(n) for n in used)
    nclamp_full = sum(mult(n) for n in used if abs(nodes[n][1]) < 1e-7)
    volume = sum((max(nodes[v][0] for v in e) - min(nodes[v][0] for v in e))
                 * (max(nodes[v][1] for v in e) - min(nodes[v][1] for v in e))
                 * (max(nodes[v][2] for v in e) - min(nodes[v][2] for v in e)) for e in elems)
    if abs(volume - AREA * L / 4) > 1e-6 * AREA * L:
        raise RuntimeError("quarter volume %.9g != %.9g" % (volume, AREA * L / 4))
    t_mesh = time.perf_counter() - t0
    runs, modes = {}, []
    for case in classes:
        job = "modal_" + case
        write_inp(os.path.join(wd, job + ".inp"), nodes, elems, used, sample, case, nmodes,
                  eltype)
        print("   class %s (%s): %d modes ..." % (case, CLASS_FAMILY[case], nmodes), end="",
              flush=True)
        wall, rss, neq = run_ccx(wd, job, threads)
        eig, meff, shapes = parse_frequency_dat(os.path.join(wd, job + ".dat"))
        if len(eig) < nmodes or any(abs(v["imag"]) > 0 for v in eig.values()):
            raise RuntimeError("ccx returned %d of %d eigenvalues (%s)" % (len(eig), nmodes, job))
        cm = []
        for k in sorted(eig):
            frac, q = beam_kinematics(case, shapes[k], nodes, sample)
            me = meff.get(k, [0.0] * 6)
            cm.append({
                "class": case, "class_mode": k,
                "freq_Hz": eig[k]["freq_Hz"], "eigenvalue": eig[k]["eigenvalue"],
                "beam_fraction": round(frac, 6), "nodal_points": sign_changes(q),
                # effective modal mass / total, in the class's own direction (the
                # quarter ratio equals the full-beam ratio; the other components
                # vanish in the full beam by symmetry)
                "effective_mass_direction": MEFF_DIR[case][0],
                "effective_mass_fraction": round(me[MEFF_DIR[case][1]]
                                                 / (POLAR_Q if case == "AA" else MASS_Q), 6),
            })
        classify(case, cm)
        modes += cm
        runs[case] = {"wall": round(wall, 2), "max_rss_MiB": round(rss, 1), "equations": neq,
                      "f_max_Hz": max(v["freq_Hz"] for v in eig.values())}
        print(" %.1f s, %.0f MiB, %d eqs: %s" % (wall, rss, neq or 0,
              " ".join("%.5g%s" % (c["freq_Hz"], "" if c["family"] != "other" else "*")
                       for c in cm)), flush=True)
        if not keep:
            for fn in os.listdir(wd):
                if fn.startswith(job + ".") and not fn.endswith((".dat", ".log")):
                    os.remove(os.path.join(wd, fn))
    if not keep:
        shutil.rmtree(wd, ignore_errors=True)
    # full-beam spectrum: union of the classes; complete up to the lowest of
    # the classes' highest computed eigenvalues
    modes.sort(key=lambda c: c["freq_Hz"])
    f_complete = min(r["f_max_Hz"] for r in runs.values())
    for i, md in enumerate(modes, 1):
        md["full_mode"] = i
        md["complete"] = md["freq_Hz"] <= f_complete * (1 + 1e-12)
    return {
        "level": m, "y_level": my, "element": eltype,
        "section": {k: p[k] for k in S.SECTION_KEYS},
        "section_quads_quarter": sum(r[2] * r[5] for r in S.section_rectangles(p, True)),
        "y_layers": len(p["y"]) - 1, "y_h_end": round(p["h_end"], 6),
        "y_h_max": round(max(b - a for a, b in zip(p["y"], p["y"][1:])), 6),
        "nodes_quarter": len(used), "elements_quarter": len(elems),
        "full_nodes": n_full, "full_elements": 4 * len(elems),
        "full_dofs": 3 * (n_full - nclamp_full),
        "flipped_elements": flipped, "mesh_seconds": round(t_mesh, 2),
        "runs": runs,
        "ccx_wall_seconds": round(sum(r["wall"] for r in runs.values()), 2),
        "ccx_max_rss_MiB": max(r["max_rss_MiB"] for r in runs.values()),
        "threads": threads, "modes_per_class": nmodes,
        "complete_below_Hz": f_complete,
        "n_complete": sum(1 for md in modes if md["complete"]),
        "modes": modes,
    }


def run_full_check(row, root, threads, keep=False):
    """Solve the full (unsymmetrized) mesh of a level for its complete modes and
    compare with the union of the four class spectra."""
    m, my, eltype = row["level"], row["y_level"], row["element"]
    p = mesh_params(m, my)
    wd = os.path.join(root, ("F_L%g_y%g" % (m, my)).replace(".", "p"))
    os.makedirs(wd, exist_ok=True)
    nodes, elems, _ = S.build_mesh(p, wd, False)
    used = sorted({n for e in elems for n in e})
    ref = [md["freq_Hz"] for md in row["modes"] if md["complete"]]
    nm = len(ref) + 2
    write_inp(os.path.join(wd, "modal_full.inp"), nodes, elems, used, None, None, nm, eltype)
    print("   full model, %d modes ..." % nm, end="", flush=True)
    wall, rss, neq = run_ccx(wd, "modal_full", threads)
    eig, _, _ = parse_frequency_dat(os.path.join(wd, "modal_full.dat"))
    if not keep:
        shutil.rmtree(wd, ignore_errors=True)
    full = [eig[k]["freq_Hz"] for k in sorted(eig)][:len(ref)]
    dev = max(abs(a / b - 1) for a, b in zip(full, ref))
    print(" %.1f s, %.0f MiB, %d eqs; max relative difference to the union of the "
          "symmetry classes over %d modes: %.1e" % (wall, rss, neq or 0, len(ref), dev),
          flush=True)
    return {"level": m, "y_level": my, "equations": neq, "wall_seconds": round(wall, 2),
            "max_rss_MiB": round(rss, 1), "modes_compared": len(ref),
            "full_model_Hz": full, "quarter_union_Hz": ref, "max_rel_difference": dev}


# ----------------------------------------------------------------------------
# Convergence, extrapolation, best estimate
# ----------------------------------------------------------------------------
P_SINGULAR = 4.0 / 3.0   # eigenvalue error order set by the 270 deg web-flange corners


def summarize(rows, n_report, tol):
    """Reported modes = the complete full-beam modes of the finest level (at
    least n_report); each is followed through the levels by its key (family
    and order, or class and rank for other modes)."""
    fin = rows[-1]
    rep = [md for md in fin["modes"] if md["complete"]]
    n_complete = len(rep)
    ok = n_complete >= n_report
    # beam modes above the completeness limit (their full-beam mode number is
    # unknown) are reported too, flagged complete = false
    rep += [md for md in fin["modes"] if not md["complete"] and md["family"] != "other"]
    table, best = [], []
    for md in rep:
        fs = []
        for r in rows:
            hit = [c for c in r["modes"] if c["key"] == md["key"]]
            fs.append(hit[0]["freq_Hz"] if hit else None)
        ent = {"full_mode": md["full_mode"] if md["complete"] else None,
               "complete": md["complete"], "key": md["key"], "family": md["family"],
               "family_text": FAMILY_TEXT[md["family"]], "order": md["order"],
               "class": md["class"], "freq_Hz_by_level": fs,
               "levels": [r["level"] for r in rows]}
        ch = None
        if len(fs) >= 2 and fs[-1] and fs[-2]:
            ch = fs[-1] / fs[-2] - 1
        ent["rel_change_last"] = ch
        b = {"key": md["key"], "family": md["family"], "order": md["order"],
             "full_mode": md["full_mode"] if md["complete"] else None,
             "complete": md["complete"], "class": md["class"],
             "finest_Hz": fs[-1], "finest_level": fin["level"], "rel_change_last": ch,
             "converged": ch is not None and abs(ch) < tol,
             "beam_fraction": md["beam_fraction"],
             "effective_mass_direction": md["effective_mass_direction"],
             "effective_mass_fraction": md["effective_mass_fraction"]}
        lv = [r["level"] for r in rows[-3:]]
        if len(fs) >= 3 and all(fs[-3:]) and lv[0] < lv[1] < lv[2]:
            h = [1.0 / r["level"] for r in rows[-3:]]
            rr = S.richardson(h, fs[-3:])
            r21 = rows[-1]["level"] / rows[-2]["level"]
            f43 = (r21 ** P_SINGULAR * fs[-1] - fs[-2]) / (r21 ** P_SINGULAR - 1)
            b["extrapolated_p4_3_Hz"] = f43
            if "extrapolated" in rr and 0.5 <= rr["order"] <= 12 and fs[-1] < fs[-2] < fs[-3]:
                b["observed_order"] = rr["order"]
                b["richardson_Hz"] = rr["extrapolated"]
                # the asymptotic order may be as low as 4/3: the spread between
                # the two extrapolations is the uncertainty (plus the GCI)
                unc = max(abs(rr["extrapolated"] - f43), rr["gci_fine"] * fs[-1])
                b["best_Hz"] = rr["extrapolated"]
                b["uncertainty_Hz"] = unc
                b["gci_fine"] = rr["gci_fine"]
                b["method"] = "three-level Richardson (observed order)"
            else:
                b["observed_order"] = rr.get("order")
                b["best_Hz"] = fs[-1]
                b["uncertainty_Hz"] = abs(fs[-1] - fs[-2])
                b["method"] = "finest level (no monotone convergence: %s)" % rr.get(
                    "note", "order %.3g" % rr.get("order", float("nan")))
        else:   # fewer than three levels (or not a refinement sequence, e.g. a y study)
            b["best_Hz"] = fs[-1]
            b["uncertainty_Hz"] = abs(fs[-1] - fs[-2]) if len(fs) >= 2 and fs[-2] else None
            b["method"] = "last level"
        table.append(ent)
        best.append(b)
    return table, best, ok


def print_summary(rows, table, best, ok, n_report, tol):
    print("\nlevels:")
    print("%5s %4s %6s %8s %9s %9s %8s %8s %7s" % ("level", "y", "quads", "layers", "nodes/Q",
          "full DOFs", "ccx s", "RSS MiB", "compl."))
    for r in rows:
        print("%5g %4g %6d %8d %9d %9d %8.1f %8.0f %7d"
              % (r["level"], r["y_level"], r["section_quads_quarter"], r["y_layers"],
                 r["nodes_quarter"], r["full_dofs"], r["ccx_wall_seconds"],
                 r["ccx_max_rss_MiB"], r["n_complete"]))
    print("\nfull-beam modes (complete up to %.6g Hz at the finest level; '-': beam modes "
          "above that limit, full-beam number unknown):" % rows[-1]["complete_below_Hz"])
    hdr = "%4s %-14s %3s %-4s" % ("mode", "family", "n", "cls") + "".join(
        " %12s" % ("L%g/y%g Hz" % (r["level"], r["y_level"])) for r in rows) + " %10s %8s %13s %10s" % (
        "rel.chg", "p_obs", "best Hz", "+-")
    print(hdr)
    print("-" * len(hdr))
    for t, b in zip(table, best):
        print("%4s %-14s %3d %-4s" % (t["full_mode"] or "-", t["family"], t["order"], t["class"])
              + "".join(" %12.6f" % f if f else " %12s" % "-" for f in t["freq_Hz_by_level"])
              + " %10.2e %8s %13.6f %10.2g" % (
                  t["rel_change_last"] if t["rel_change_last"] is not None else float("nan"),
                  "%.2f" % b["observed_order"] if b.get("observed_order") else "-",
                  b["best_Hz"], b["uncertainty_Hz"] or 0.0))
    if not ok:
        print("WARNING: only %d complete modes (< %d): increase --modes"
              % (sum(1 for t in table if t["complete"]), n_report))
    bad = [(r["level"], md["key"], md["nodal_points"]) for r in rows for md in r["modes"]
           if not md["order_consistent"]]
    if bad:
        print("WARNING: beam modes whose sign changes along y do not match their order: %s"
              % bad)
    glob = [t for t in table if t["family"] != "other" and t["rel_change_last"] is not None]
    if glob:
        worst = max(abs(t["rel_change_last"]) for t in glob)
        print("largest relative change of a beam mode between the two finest levels: %.2e (%s %g)"
              % (worst, "<" if worst < tol else ">=", tol))


def software():
    ver, pkg = S.ccx_version()
    return {"ccx": ver, "calculix_ccx_package": pkg, "gmsh": S.gmsh_version()}


def write_json(path, rows, table, best, ok, n_report, tol, meta):
    fams = {}
    for b in best:
        fams.setdefault(b["family"], []).append(b["key"])
    ref = {
        "problem": {
            "description": "natural frequencies of the seed-like I-beam cantilever "
                           "(same beam as ../ibeam_ccx)",
            "units": "mm, N, MPa, s, t (frequencies in Hz)",
            "length": L, "clamp": "all displacements zero on y = 0, free elsewhere",
            "section": {"flanges": "x in [-20.5, 20.5], z in +-[20.5, 23.5]",
                        "web": "x in [-1.5, 1.5], z in [-20.5, 20.5]", "area": AREA},
            "E": E, "nu": NU, "density": RHO,
        },
        "families": {k: FAMILY_TEXT[k] for k in FAMILY_ORDER},
        "symmetry_classes": {
            c: {"x0_plane": "symmetric (u_x = 0)" if a > 0 else "antisymmetric (u_y = u_z = 0)",
                "z0_plane": "symmetric (u_z = 0)" if b > 0 else "antisymmetric (u_x = u_y = 0)",
                "beam_family": CLASS_FAMILY[c]}
            for c, (a, b, _, _) in S.CASES.items()},
        "best": {
            "finest_level": rows[-1]["level"],
            "complete_below_Hz": rows[-1]["complete_below_Hz"],
            "enough_modes": ok, "tolerance": tol,
            "modes": best,
            "notes": "finest_Hz = finest level (consistent-mass Rayleigh-Ritz: an upper "
                     "bound); best_Hz = three-level Richardson extrapolation with the observed "
                     "order where the three levels decrease monotonically, else the finest "
                     "value; uncertainty_Hz = max(|Richardson - two-level extrapolation with "
                     "p = 4/3|, GCI_fine) or, without Richardson, the last change",
        },
        "convergence": table,
        "beam_theory": beam_theory(),
        "levels": rows,
        "full_model_checks": meta.get("full_model_checks") or [],
        "method": {
            "solver": "CalculiX ccx *FREQUENCY (SPOOLES shift-invert, ARPACK Lanczos), "
                      "consistent mass",
            "element": rows[-1]["element"],
            "model": "quarter x >= 0, z >= 0, one eigenvalue run per symmetry class; "
                     "full-beam spectrum = union of the four class spectra",
            "mesh": "gmsh structured hex20 of ../ibeam_ccx/make_reference.py "
                    "(level_params, write_geo, build_mesh reused); section counts "
                    "ceil(level * %s); y layers %g mm at both ends growing by %g to %g mm, "
                    "all divided by the y level" % (S.BASE, S.Y_H_END, S.Y_GROWTH, S.Y_H_MAX),
            "classification": "least-squares fit of the class's beam kinematics (rigid "
                              "section + warping for torsion) at %d section points on every "
                              "node plane; beam mode if the fit explains >= %g of |u|^2, "
                              "else other/local; order = rank in the family (checked "
                              "against the sign changes along y)"
                              % (len(SAMPLE_XZ), BEAM_FRACTION_MIN),
            "families_found": fams,
        },
        "software": meta["software"], "machine": meta["machine"],
        "total_wall_seconds": meta["total_wall_seconds"], "date": meta["date"],
        "command": meta.get("command"),
        "script": "tests/verification/reference/ibeam_ccx_modal/make_reference.py",
    }
    with open(path, "w") as f:
        json.dump(ref, f, indent=2)
        f.write("\n")
    print("\nwrote", path)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--levels", type=float, nargs="*", default=None,
                    help="refinement levels m (default %s); the section counts are "
                         "ceil(m * base)" % DEFAULT_LEVELS)
    ap.add_argument("--y-levels", type=float, nargs="*", default=None,
                    help="y refinement level for each level (default: equal to the level, "
                         "so section and y are refined together)")
    ap.add_argument("--modes", type=int, default=DEFAULT_MODES,
                    help="eigenvalues per symmetry class (default %d)" % DEFAULT_MODES)
    ap.add_argument("--report", type=int, default=DEFAULT_REPORT,
                    help="minimum number of complete full-beam modes (default %d)"
                         % DEFAULT_REPORT)
    ap.add_argument("--classes", nargs="*", default=list(S.CASES), choices=list(S.CASES),
                    help="symmetry classes to solve (default all four)")
    ap.add_argument("--tol", type=float, default=TOL,
                    help="relative change between the two finest levels (default %g)" % TOL)
    ap.add_argument("--full-check", type=float, nargs="*", default=None,
                    help="levels (of --levels) also solved as full models, to check the "
                         "symmetry classes (default %s with the default ladder)"
                         % FULL_CHECK_LEVELS)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--element", default="C3D20", choices=["C3D20", "C3D20R"])
    ap.add_argument("--workdir", default="/tmp/ibeam_ccx_modal")
    ap.add_argument("--json", default=None,
                    help="output json (default: reference.json next to this script, only "
                         "for the default ladder)")
    ap.add_argument("--keep", action="store_true", help="keep the scratch folders")
    ap.add_argument("--reanalyze", metavar="JSON", default=None,
                    help="recompute the summaries of an existing json without solving")
    a = ap.parse_args()
    if a.reanalyze:
        d = json.load(open(a.reanalyze))
        rows = d["levels"]
        table, best, ok = summarize(rows, a.report, a.tol)
        print_summary(rows, table, best, ok, a.report, a.tol)
        meta = {k: d.get(k) for k in ("software", "machine", "total_wall_seconds", "date",
                                      "command", "full_model_checks")}
        write_json(a.reanalyze, rows, table, best, ok, a.report, a.tol, meta)
        return
    for exe in ("gmsh", "ccx", "nice"):
        if shutil.which(exe) is None:
            sys.exit("%s not found (apt-get install -y %s)"
                     % (exe, {"ccx": "calculix-ccx"}.get(exe, exe)))
    os.nice(19)   # gmsh and the Python work too; ccx is started with nice -n 19
    default = (a.levels is None and a.y_levels is None and a.modes == DEFAULT_MODES
               and a.element == "C3D20" and len(a.classes) == 4)
    levels = a.levels if a.levels else DEFAULT_LEVELS
    ylev = a.y_levels if a.y_levels else levels
    if len(ylev) != len(levels):
        sys.exit("--y-levels needs one value per level")
    json_path = a.json or (os.path.join(HERE, "reference.json") if default else None)
    created = not os.path.exists(a.workdir)
    os.makedirs(a.workdir, exist_ok=True)
    t0 = time.perf_counter()
    print("beam theory (thin-walled):", json.dumps(
        {k: [round(v, 1) for v in val] for k, val in beam_theory().items()
         if k.endswith("_Hz")}), flush=True)
    rows = []
    for m, my in zip(levels, ylev):
        p = mesh_params(m, my)
        print("level %g, y level %g: section %s, %d layers (%.3g..%.3g mm)"
              % (m, my, {k: p[k] for k in S.SECTION_KEYS}, len(p["y"]) - 1, p["h_end"],
                 max(b - c for c, b in zip(p["y"], p["y"][1:]))), flush=True)
        rows.append(run_level(m, my, a.workdir, a.threads, a.modes, a.classes, a.element,
                              a.keep))
        r = rows[-1]
        print("   %d full-beam DOFs, ccx %.1f s, max RSS %.0f MiB, %d modes complete below "
              "%.5g Hz" % (r["full_dofs"], r["ccx_wall_seconds"], r["ccx_max_rss_MiB"],
                           r["n_complete"], r["complete_below_Hz"]), flush=True)
    fc_levels = a.full_check if a.full_check is not None else \
        (FULL_CHECK_LEVELS if default else [])
    checks = []
    for r in rows:
        if r["level"] in fc_levels:
            print("level %g, y level %g: full-model check" % (r["level"], r["y_level"]),
                  flush=True)
            checks.append(run_full_check(r, a.workdir, a.threads, a.keep))
    if created and not a.keep:
        shutil.rmtree(a.workdir, ignore_errors=True)
    table, best, ok = summarize(rows, a.report, a.tol)
    print_summary(rows, table, best, ok, a.report, a.tol)
    meta = {"software": software(), "machine": S.machine(),
            "total_wall_seconds": round(time.perf_counter() - t0, 1),
            "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
            "command": " ".join(["python3 make_reference.py"] + sys.argv[1:]),
            "full_model_checks": checks}
    print("total wall time %.1f s" % meta["total_wall_seconds"])
    if json_path:
        write_json(json_path, rows, table, best, ok, a.report, a.tol, meta)


if __name__ == "__main__":
    main()
