# Speed against error of the PD cantilever block (share/scenes/pd_cantilever.yaml: 10 × 40 × 10 mm,
# clamped through a fictitious layer y ∈ [−δ, 0], 100 N over the slab y ∈ [39, 40]) against the
# converged CalculiX C3D20 solid (tests/verification/reference/pd_cantilever, finest level) at the
# tip probe: grid spacing Δx = 1 and 0.5 mm, horizon δ/Δx = 2, 3, 4. The clamp layer is always δ
# thick. At Δx = 0.5 the probe (5.5, 39.5, 5.5) is a cell corner, so the nearest particle
# (5.25, 39.75, 5.25) is probed, and CG preconditioned by the factor of the bond part replaces
# CHOLMOD (same u_z to 7 digits, a fraction of the time and memory). Two models add surface_correction: affine (docs/pd.md), which makes every
# family exact for affine fields. Δx = 0.5 with δ/Δx = 3 takes ≈ 5 min and 7.3 GB (marked slow); δ/Δx = 4
# there would exceed 8 GB and is left out. PD at δ/Δx = 2 is ≈ 22 % too stiff here (docs/pd.md): the error column
# shows how that gap moves with Δx and δ.
title: PD cantilever block
scene: ../scenes/pd_cantilever.yaml
probes: [tip]
component: z
reference:
  source: "CalculiX C3D20, finest level (tests/verification/reference/pd_cantilever)"
  values: {tip: -0.03411387}
models:
  - {name: "Δx=1 δ/Δx=2", set: []}
  - {name: "Δx=1 δ/Δx=3", set: ["bodies.block.horizon_factor=3", "bodies.block.region.min=[0, -3, 0]", "constraints.0.at.y=[-3, 0]"]}
  - {name: "Δx=1 δ/Δx=4", set: ["bodies.block.horizon_factor=4", "bodies.block.region.min=[0, -4, 0]", "constraints.0.at.y=[-4, 0]"]}
  - {name: "Δx=0.5 δ/Δx=2", set: ["bodies.block.spacing=0.5", "bodies.block.region.min=[0, -1, 0]", "constraints.0.at.y=[-1, 0]", "probes.tip.at=[5.25, 39.75, 5.25]", "solver={type: cg, preconditioner: bond_factor, tolerance: 1e-9}"]}
  - {name: "Δx=1 δ/Δx=2 affine", set: ["bodies.block.surface_correction=affine"]}
  - {name: "Δx=0.5 δ/Δx=2 affine", set: ["bodies.block.surface_correction=affine", "bodies.block.spacing=0.5", "bodies.block.region.min=[0, -1, 0]", "constraints.0.at.y=[-1, 0]", "probes.tip.at=[5.25, 39.75, 5.25]", "solver={type: cg, preconditioner: bond_factor, tolerance: 1e-9}"]}
  - {name: "Δx=0.5 δ/Δx=3", slow: true, set: ["bodies.block.spacing=0.5", "bodies.block.horizon_factor=3", "bodies.block.region.min=[0, -1.5, 0]", "constraints.0.at.y=[-1.5, 0]", "probes.tip.at=[5.25, 39.75, 5.25]", "solver={type: cg, preconditioner: bond_factor, tolerance: 1e-9}"]}
