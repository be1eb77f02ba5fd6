# The seed-like I-beam (docs/seed_ibeam.md) as the seed's L9–PD model: a peridynamic block over the
# whole section for 400 ≤ y ≤ 600 (Δx = 1 mm, δ = 2 mm, 201 layers of 369 particles: 222507 DOFs),
# embedded in the L9 beam (10 B4 elements) and tied to it by Lagrange multipliers.
# Here the block replaces the whole section over 400..600: the beam is cut there and the two
# beam pieces are tied to the block only through its end layers y = 400 and y = 600 (interface
# 2 × 369 particles). Compare with ibeam_l9_pd.yaml (the seed's thinned remainder). The block uses
# surface_correction: affine (docs/pd.md).
title: seed-like I-beam, L9–PD (PD block replaces the whole section)
materials:
  al: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2}
sections:
  ibeam: {type: i_section, flange_width: 41, flange_thickness: 3, web_thickness: 3, height: 47,
          mesh: {element: L9, divisions: {flange: [2, 1, 2], flange_thickness: 1, web: 4}}}
bodies:
  beam: {type: cuf_beam, section: ibeam, material: al, expansion: {type: lagrange},
         axis: {from: 0, to: 1000, elements: 10, element: B4},
         remove: [{parts: [flanges, web], from: 400, to: 600}]}
  crack_zone: {type: osb_pd, material: al, spacing: 1, horizon: 2, surface_correction: affine,
               region: {type: extruded_section, section: ibeam, from: 399.5, to: 600.5}}
couplings:
  - {type: lagrange_multiplier, bodies: [beam, crack_zone]}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
loads:
  - {type: surface_traction, body: beam, y: 1000, patch: {x: [16.5, 20.5], z: [20.5, 23.5]},
     total_force: [0, 0, -30]}
probes:
  A: {at: [0, 1000, 0], body: beam}
  B: {at: [20.5, 1000, 23.5], body: beam}
  C: {at: [0, 500, 0], body: crack_zone}
outputs:
  - {type: vtu}
  - {type: axis_csv}
  - {type: figure, view: deformed, field: u_z, undeformed: true}
  - {type: figure, view: section_stress, y: 400, field: stress_yy}
  - {type: figure, view: section_stress, y: 400, field: stress_yz}
