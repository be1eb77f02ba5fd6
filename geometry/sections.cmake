# Cross-sections: the shape catalogue (section_shapes.cpp, section_layout.cpp: plain geometry) and
# its meshing through the gmsh C++ API (Debian: libgmsh-dev). gmsh.h is included by section_gmsh.cpp
# only, so gmsh is a private dependency of peribeam_geometry.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY NAMES gmsh REQUIRED)
target_sources(peribeam_geometry PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/section_layout.cpp
  ${CMAKE_CURRENT_LIST_DIR}/section_shapes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/section_gmsh.cpp)
target_include_directories(peribeam_geometry PRIVATE ${GMSH_INCLUDE_DIR})
target_link_libraries(peribeam_geometry PRIVATE ${GMSH_LIBRARY})
