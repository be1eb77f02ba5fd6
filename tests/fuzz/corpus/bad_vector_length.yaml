materials:
  steel: {type: isotropic, youngs_modulus: 210000, poisson_ratio: 0.3}
bodies:
  chain: {type: spring_chain, from: 0, to: 1000, springs: 4}
constraints:
  - {type: clamp, body: chain, at: {y: 0}}
loads:
  - {type: point_force, at: [0, 1000, 0], force: [0, -1]}
probes:
  tip: [0, 1000, 0]
solver: {type: umfpack, constraints: eliminate}
