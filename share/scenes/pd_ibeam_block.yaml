# The PD block of the seed-like I-beam alone (docs/seed_ibeam.md): the whole I-section (369 particles per
# layer at Δx = 1 mm, δ = 2 mm) extruded over y ∈ [399.5, 600.5] — 201 layers, 74169 particles,
# 222507 DOFs, as in ibeam_l9_pd.yaml. Clamped over the first two layers (one horizon), 30 N in −z
# spread over the last layer. A scaling benchmark (share/bench/pd_block.yaml) varies the length.
# The default solver (auto) applies K from the bond lists without storing it (petsc matrix-free,
# CG with GAMG on the bond part P): ≈ 42 iterations, the whole scene to results in ≈ 7 s and 0.7 GB.
# CG preconditioned by the CHOLMOD factor of P (--set 'solver={type: cg, preconditioner:
# bond_factor, tolerance: 1e-10}') needs 9 iterations but ≈ 22 s and 2.5 GB, CHOLMOD on K ≈ 49 s and
# 6.3 GB (docs/pd.md, "Solvers").
title: I-beam PD block (201 layers)
materials:
  al: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2}
sections:
  ibeam: {type: i_section, flange_width: 41, flange_thickness: 3, web_thickness: 3, height: 47}
bodies:
  block: {type: osb_pd, material: al, spacing: 1, horizon: 2,
          region: {type: extruded_section, section: ibeam, from: 399.5, to: 600.5}}
constraints:
  - {type: clamp, body: block, at: {y: [399.5, 401.5]}}
loads:
  - {type: distributed_force, body: block, at: {y: [599.5, 600.5]}, total_force: [0, 0, -30]}
probes:
  tip: {at: [0, 600, 0], body: block}
solver: {type: auto, tolerance: 1e-10}
