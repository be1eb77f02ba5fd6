# Natural modes of the seed-like I-beam with a peridynamic block: L9 beam (25 B4 elements, element
# boundaries every 40 mm), the whole section replaced over 480 ≤ y ≤ 520 by an OSB block (Δx = 1 mm,
# δ = 2 mm, 41 layers of 369 particles, surface_correction: affine) tied to the beam through its end
# layers. The block carries its stiffness and a lumped mass ρ Δx³ per particle; the couplings are
# eliminated from K and M alike. Compare with ibeam_modal_l9.yaml at 25 elements (docs/modal.md).
title: seed-like I-beam, modes, L9–PD (block replaces the section over 480..520)
materials:
  al: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2, density: 2.7e-9}
sections:
  ibeam: {type: i_section, flange_width: 41, flange_thickness: 3, web_thickness: 3, height: 47,
          mesh: {element: L9, divisions: {flange: [2, 1, 2], flange_thickness: 1, web: 4}}}
bodies:
  beam: {type: cuf_beam, section: ibeam, material: al, expansion: {type: lagrange},
         axis: {from: 0, to: 1000, elements: 25, element: B4},
         remove: [{parts: [flanges, web], from: 480, to: 520}]}
  block: {type: osb_pd, material: al, spacing: 1, horizon: 2, surface_correction: affine,
          region: {type: extruded_section, section: ibeam, from: 479.5, to: 520.5}}
couplings:
  - {type: lagrange_multiplier, bodies: [beam, block]}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
analysis: {type: modal, modes: 8}
probes:
  A: {at: [0, 1000, 0], body: beam}
  B: {at: [20.5, 1000, 23.5], body: beam}
  C: {at: [0, 500, 0], body: block}
outputs:
  - {type: vtu}
  - {type: figure, mode: 2, field: displacement_magnitude, camera: iso}
