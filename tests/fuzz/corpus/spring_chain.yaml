# A chain of 10 linear springs along y, clamped at y = 0 and pulled at the tip.
# Closed form: u_y(y) = F·y/EA, u_z(y) = F_z·y/GA. The smallest real scene; it exercises the whole
# pipeline (scene, dofs, assembly, CHOLMOD, probes, results.json) until the beam plugins land.
title: spring chain in tension and shear
materials:
  steel: {type: isotropic, youngs_modulus: 210000, poisson_ratio: 0.3}
bodies:
  chain: {type: spring_chain, from: 0, to: 1000, springs: 10, axial_stiffness: 2.1e7, transverse_stiffness: 8.0e6}
constraints:
  - {type: clamp, body: chain, at: {y: 0}}
loads:
  - {type: point_force, body: chain, at: [0, 1000, 0], force: [0, 1000, -500]}
probes:
  tip: [0, 1000, 0]
  middle: {at: [0, 500, 0], body: chain}
solver: {type: cholmod}
