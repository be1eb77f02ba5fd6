# The seed-like I-beam (docs/seed_ibeam.md) (after Enea et al., AIDAA 2021), FE only, TE-1 expansion.
# Units: mm, N, MPa. Cantilever y ∈ [0, 1000] clamped at y = 0; flanges 41 × 3, web 3 thick,
# height 47 (area 369); 30 N in −z spread over the free-end patch x ∈ [16.5, 20.5], z ∈ [20.5, 23.5]
# (the seed used a point force at B, whose 3D displacement is singular). With 10 B4 elements
# TE-1 has 3·3·31 = 279 DOFs; the L9 section mesh only carries the section integrals.
title: seed-like I-beam, TE-1
materials:
  al: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2}
sections:
  ibeam: {type: i_section, flange_width: 41, flange_thickness: 3, web_thickness: 3, height: 47,
          mesh: {element: L9, divisions: {flange: [2, 1, 2], flange_thickness: 1, web: 4}}}
bodies:
  beam: {type: cuf_beam, section: ibeam, material: al, expansion: {type: taylor, order: 1},
         axis: {from: 0, to: 1000, elements: 10, element: B4}}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
loads:
  - {type: surface_traction, body: beam, y: 1000, patch: {x: [16.5, 20.5], z: [20.5, 23.5]},
     total_force: [0, 0, -30]}
probes:
  A: [0, 1000, 0]
  B: [20.5, 1000, 23.5]
