# peribeam_geometry: cross-sections (gmsh, in sections.cmake) and particle grids (CGAL, in
# particles.cmake). Plain headers only: gmsh and CGAL headers never leave their .cpp files.
add_library(peribeam_geometry STATIC quadrature.cpp section_mesh.cpp)
target_include_directories(peribeam_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(peribeam_geometry PUBLIC peribeam_core)
include(${CMAKE_CURRENT_SOURCE_DIR}/sections.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/particles.cmake OPTIONAL)
