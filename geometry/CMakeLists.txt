# Cross-sections (gmsh) and particle grids (CGAL) arrive with the beam and PD plugins.
