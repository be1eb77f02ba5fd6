# Square cantilever: 0.1 m × 0.1 m × 1 m aluminium, 1 kN at the tip centre, 5 B4 elements.
# Units: mm, N, MPa. Euler–Bernoulli: w = P L³/(3 E I) = 1000·1e9/(3·70000·8.333e6) = 0.5714 mm,
# plus shear P L/(κ G A) ≈ 0.0005 mm.
title: square cantilever, TE-2
materials:
  al: {type: isotropic, youngs_modulus: 70000, poisson_ratio: 0.3}
sections:
  square: {type: rectangle, width: 100, height: 100, mesh: {element: L9, divisions: {x: 2, z: 2}}}
bodies:
  beam: {type: cuf_beam, section: square, material: al, expansion: {type: taylor, order: 2},
         axis: {from: 0, to: 1000, elements: 5, element: B4}}
constraints:
  - {type: clamp, body: beam, at: {y: 0}}
loads:
  - {type: point_force, body: beam, at: [0, 1000, 0], force: [0, 0, -1000]}
probes:
  tip: [0, 1000, 0]
  mid: [0, 500, 0]
