# Natural modes of the seed-like I-beam (share/scenes/ibeam_l9.yaml: cantilever y ∈ [0, 1000]
# clamped at y = 0, flanges 41 × 3, web 3, height 47), LE with the seed's 5+5+4-cell L9 section.
# Units: mm, N, MPa, s: density in t/mm³ (aluminium 2.7e-9), frequencies in Hz. The open section's
# torsional modes (warping restrained at the clamp) and the flanges' local deformation are what a
# Lagrange expansion captures and a Taylor one of low order does not; docs/modal.md compares TE-N,
# LE and a CalculiX C3D20 solid (tests/verification/reference/ibeam_ccx_modal).
title: seed-like I-beam, modes, LE (L9, 5+5+4 cells)
materials:
  al: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2, density: 2.7e-9}
sections:
  ibeam: {type: i_section, flange_width: 41, flange_thickness: 3, web_thickness: 3, height: 47,
          mesh: {element: L9, divisions: {flange: [2, 1, 2], flange_thickness: 1, web: 4}}}
bodies:
  beam: {type: cuf_beam, section: ibeam, material: al, expansion: {type: lagrange},
         axis: {from: 0, to: 1000, elements: 20, element: B4}}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
analysis: {type: modal, modes: 12}
probes:
  A: [0, 1000, 0]
  B: [20.5, 1000, 23.5]
outputs:
  - {type: vtu}
  - {type: figure, mode: 1, field: u_x, camera: iso}
  - {type: figure, mode: 2, field: displacement_magnitude, camera: iso}
