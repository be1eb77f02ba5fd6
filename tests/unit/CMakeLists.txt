# One executable per source folder under test; each line below is one suite.
peribeam_test(unit_core unit
  core/test_params.cpp core/test_scene.cpp core/test_solvers.cpp core/test_assembly.cpp core/test_registry.cpp
  core/test_cli.cpp)
peribeam_test(unit_geometry unit geometry/test_quadrature.cpp)
target_link_libraries(unit_geometry PRIVATE peribeam_geometry)
peribeam_test(unit_tools unit tools/test_vtu.cpp)
target_link_libraries(unit_tools PRIVATE peribeam_vtk)
peribeam_test(unit_cuf_beam unit cuf_beam/test_cuf.cpp)
target_link_libraries(unit_cuf_beam PRIVATE peribeam_cuf_beam)
peribeam_test(unit_sections unit geometry/test_sections.cpp)
target_link_libraries(unit_sections PRIVATE peribeam_geometry peribeam_vtk)
peribeam_test(unit_particle_grid unit geometry/test_particle_grid.cpp)
target_link_libraries(unit_particle_grid PRIVATE peribeam_geometry)
peribeam_test(unit_osb_pd unit osb_pd/test_pd_stiffness.cpp osb_pd/test_pd_scenes.cpp osb_pd/test_pd_dilatation.cpp)
target_link_libraries(unit_osb_pd PRIVATE peribeam_osb_pd)
peribeam_test(unit_figures unit tools/test_figures.cpp)
target_link_libraries(unit_figures PRIVATE peribeam_vtk)
