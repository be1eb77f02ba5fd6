# Particle grids: boxes and extruded sections in plain C++, triangle surfaces through CGAL (one
# translation unit, always optimised: CGAL's predicates are unusably slow at -O0).
find_package(CGAL REQUIRED)
target_sources(peribeam_geometry PRIVATE ${CMAKE_CURRENT_LIST_DIR}/particle_grid_box.cpp
                                         ${CMAKE_CURRENT_LIST_DIR}/particle_grid.cpp)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/particle_grid.cpp PROPERTIES COMPILE_OPTIONS "-O2;-DNDEBUG")
target_link_libraries(peribeam_geometry PRIVATE CGAL::CGAL)
