# PD cantilever block: 10 × 40 × 10 mm (x, y, z), Δx = 1 mm, δ = 2Δx, E = 75 GPa, ν = 0.2. The block
# is clamped through a fictitious layer of thickness δ below y = 0 (y ∈ [−2, 0]); 100 N in −z are spread
# over the end layer y ∈ [39, 40]. Tip u_z ≈ −0.0266 mm against −0.034 mm from Timoshenko beam theory:
# at δ = 2Δx the truncated families near the free faces are too stiff (see docs/pd.md). Against a
# converged CalculiX C3D20 solid (tests/verification/reference/pd_cantilever) PD/CalculiX = 0.781.
title: PD cantilever block
materials:
  al: {type: isotropic, youngs_modulus: 75000, poisson_ratio: 0.2}
bodies:
  block: {type: osb_pd, material: al, spacing: 1, horizon_factor: 2,
          region: {type: box, min: [0, -2, 0], max: [10, 40, 10]}}
constraints:
  - {type: clamp, body: block, at: {y: [-2, 0]}}
loads:
  - {type: distributed_force, body: block, at: {y: [39, 40]}, total_force: [0, 0, -100]}
probes:
  tip: {at: [5.5, 39.5, 5.5], body: block}
solver: {type: cholmod}
