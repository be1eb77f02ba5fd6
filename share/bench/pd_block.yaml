# Scaling of the PD block of the seed-like I-beam (share/scenes/pd_ibeam_block.yaml: 369 particles
# per layer, Δx = 1 mm, δ = 2 mm) with its length: 25 … 600 layers, 9225 … 221400 particles. Each
# `group` gets a fitted power law t ≈ c·nᵖ of build (neighbour search), assembly and solve time.
# The scene's solver (auto: petsc matrix-free, CG with GAMG on the bond part P), CG preconditioned
# by the bond-part factor and CG/Jacobi run at every size;
# CHOLMOD on K up to 201 layers (6.3 GB there; 600 layers would need ≈ 3× that). Lengths change the problem, so no error is computed. The largest sizes are slow
# (minutes each): `peribeam bench share/bench/pd_block.yaml --slow`.
title: I-beam PD block, scaling with length
scene: ../scenes/pd_ibeam_block.yaml
reference: none
probes: [tip]
component: z
models:
  - {name: CG 25 layers, group: PD CG/Jacobi, set: ["solver={type: cg, preconditioner: jacobi, tolerance: 1e-8}", "bodies.block.region.to=424.5", "loads.0.at.y=[423.5, 424.5]", "probes.tip.at=[0, 424, 0]"]}
  - {name: CG 50 layers, group: PD CG/Jacobi, set: ["solver={type: cg, preconditioner: jacobi, tolerance: 1e-8}", "bodies.block.region.to=449.5", "loads.0.at.y=[448.5, 449.5]", "probes.tip.at=[0, 449, 0]"]}
  - {name: CG 100 layers, group: PD CG/Jacobi, set: ["solver={type: cg, preconditioner: jacobi, tolerance: 1e-8}", "bodies.block.region.to=499.5", "loads.0.at.y=[498.5, 499.5]", "probes.tip.at=[0, 499, 0]"]}
  - {name: CG 201 layers, group: PD CG/Jacobi, set: ["solver={type: cg, preconditioner: jacobi, tolerance: 1e-8}"]}
  - {name: CG 400 layers, group: PD CG/Jacobi, slow: true, set: ["solver={type: cg, preconditioner: jacobi, tolerance: 1e-8}", "bodies.block.region.to=799.5", "loads.0.at.y=[798.5, 799.5]", "probes.tip.at=[0, 799, 0]"]}
  - {name: CG 600 layers, group: PD CG/Jacobi, slow: true, set: ["solver={type: cg, preconditioner: jacobi, tolerance: 1e-8}", "bodies.block.region.to=999.5", "loads.0.at.y=[998.5, 999.5]", "probes.tip.at=[0, 999, 0]"]}
  - {name: CG-bond 25 layers, group: PD CG/bond factor, set: ["solver={type: cg, preconditioner: bond_factor, tolerance: 1e-10}", "bodies.block.region.to=424.5", "loads.0.at.y=[423.5, 424.5]", "probes.tip.at=[0, 424, 0]"]}
  - {name: CG-bond 50 layers, group: PD CG/bond factor, set: ["solver={type: cg, preconditioner: bond_factor, tolerance: 1e-10}", "bodies.block.region.to=449.5", "loads.0.at.y=[448.5, 449.5]", "probes.tip.at=[0, 449, 0]"]}
  - {name: CG-bond 100 layers, group: PD CG/bond factor, set: ["solver={type: cg, preconditioner: bond_factor, tolerance: 1e-10}", "bodies.block.region.to=499.5", "loads.0.at.y=[498.5, 499.5]", "probes.tip.at=[0, 499, 0]"]}
  - {name: CG-bond 201 layers, group: PD CG/bond factor, set: ["solver={type: cg, preconditioner: bond_factor, tolerance: 1e-10}"]}
  - {name: CG-bond 400 layers, group: PD CG/bond factor, slow: true, set: ["solver={type: cg, preconditioner: bond_factor, tolerance: 1e-10}", "bodies.block.region.to=799.5", "loads.0.at.y=[798.5, 799.5]", "probes.tip.at=[0, 799, 0]"]}
  - {name: CG-bond 600 layers, group: PD CG/bond factor, slow: true, set: ["solver={type: cg, preconditioner: bond_factor, tolerance: 1e-10}", "bodies.block.region.to=999.5", "loads.0.at.y=[998.5, 999.5]", "probes.tip.at=[0, 999, 0]"]}
  - {name: Matrix-free 25 layers, group: PD matrix-free, set: ["solver={type: auto, tolerance: 1e-10}", "bodies.block.region.to=424.5", "loads.0.at.y=[423.5, 424.5]", "probes.tip.at=[0, 424, 0]"]}
  - {name: Matrix-free 50 layers, group: PD matrix-free, set: ["solver={type: auto, tolerance: 1e-10}", "bodies.block.region.to=449.5", "loads.0.at.y=[448.5, 449.5]", "probes.tip.at=[0, 449, 0]"]}
  - {name: Matrix-free 100 layers, group: PD matrix-free, set: ["solver={type: auto, tolerance: 1e-10}", "bodies.block.region.to=499.5", "loads.0.at.y=[498.5, 499.5]", "probes.tip.at=[0, 499, 0]"]}
  - {name: Matrix-free 201 layers, group: PD matrix-free, set: ["solver={type: auto, tolerance: 1e-10}"]}
  - {name: Matrix-free 400 layers, group: PD matrix-free, slow: true, set: ["solver={type: auto, tolerance: 1e-10}", "bodies.block.region.to=799.5", "loads.0.at.y=[798.5, 799.5]", "probes.tip.at=[0, 799, 0]"]}
  - {name: Matrix-free 600 layers, group: PD matrix-free, slow: true, set: ["solver={type: auto, tolerance: 1e-10}", "bodies.block.region.to=999.5", "loads.0.at.y=[998.5, 999.5]", "probes.tip.at=[0, 999, 0]"]}
  - {name: CHOLMOD 25 layers, group: PD CHOLMOD, set: ["solver={type: cholmod}", "bodies.block.region.to=424.5", "loads.0.at.y=[423.5, 424.5]", "probes.tip.at=[0, 424, 0]"]}
  - {name: CHOLMOD 50 layers, group: PD CHOLMOD, set: ["solver={type: cholmod}", "bodies.block.region.to=449.5", "loads.0.at.y=[448.5, 449.5]", "probes.tip.at=[0, 449, 0]"]}
  - {name: CHOLMOD 100 layers, group: PD CHOLMOD, set: ["solver={type: cholmod}", "bodies.block.region.to=499.5", "loads.0.at.y=[498.5, 499.5]", "probes.tip.at=[0, 499, 0]"]}
  - {name: CHOLMOD 201 layers, group: PD CHOLMOD, slow: true, set: ["solver={type: cholmod}"]}
