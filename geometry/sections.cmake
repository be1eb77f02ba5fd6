# Cross-sections: the shape catalogue (section_shapes.cpp, section_layout.cpp: plain geometry) and
# its meshing through the gmsh C++ API (Debian: libgmsh-dev). gmsh.h is included by gmsh_mesher.cpp
# only, which is the module libperibeam_gmsh.so (cmake/peribeam_module.cmake): section_gmsh.cpp
# opens it the first time a section is meshed, so gmsh and OpenCASCADE load only then.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY NAMES gmsh REQUIRED)
peribeam_module(peribeam_gmsh ${CMAKE_CURRENT_LIST_DIR}/gmsh_mesher.cpp ${CMAKE_CURRENT_LIST_DIR}/section_layout.cpp)
target_include_directories(peribeam_gmsh PRIVATE ${GMSH_INCLUDE_DIR})
target_link_libraries(peribeam_gmsh PRIVATE peribeam_core ${GMSH_LIBRARY})

target_sources(peribeam_geometry PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/section_layout.cpp
  ${CMAKE_CURRENT_LIST_DIR}/section_shapes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/section_gmsh.cpp)
add_dependencies(peribeam_geometry peribeam_gmsh)
