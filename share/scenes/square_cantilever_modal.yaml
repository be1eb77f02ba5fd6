# Natural modes of the square cantilever (share/scenes/square_cantilever.yaml): 100 mm × 100 mm ×
# 1 m aluminium, clamped at y = 0. Units: mm, N, MPa, so mass is in tonnes (density t/mm³) and
# frequencies come out in Hz. Euler–Bernoulli, f_n = (β_n L)² / (2π L²) · sqrt(E I / (ρ A)):
# 82.2, 515, 1443 Hz in each bending plane (β₁L = 1.8751, β₂L = 4.6941, β₃L = 7.8548); the first
# axial mode f = sqrt(E/ρ) / (4 L) = 1273 Hz; Saint-Venant torsion f = sqrt(G J / (ρ I_p)) / (4 L)
# = 725 Hz. Shear and rotary inertia (Timoshenko) lower the higher bending modes of this stocky
# beam (L/h = 10) by several per cent; docs/modal.md compares the models.
title: square cantilever, modes, TE-3
materials:
  al: {type: isotropic, youngs_modulus: 70000, poisson_ratio: 0.3, density: 2.7e-9}
sections:
  square: {type: rectangle, width: 100, height: 100, mesh: {element: L9, divisions: {x: 2, z: 2}}}
bodies:
  beam: {type: cuf_beam, section: square, material: al, expansion: {type: taylor, order: 3},
         axis: {from: 0, to: 1000, elements: 10, element: B4}}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
analysis: {type: modal, modes: 10}
probes:
  tip: [0, 1000, 0]
  corner: [50, 1000, 50]
outputs:
  - {type: vtu}
  - {type: figure, mode: 1, field: u_x}
  - {type: figure, mode: 3, field: displacement_magnitude}
