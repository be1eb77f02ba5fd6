add_library(peribeam_cuf_beam STATIC
  axial_mesh.cpp cuf_kernels.cpp expansion.cpp taylor_expansion.cpp lagrange_expansion.cpp cuf_beam.cpp
  surface_traction.cpp line_load.cpp register_plugin.cpp)
target_link_libraries(peribeam_cuf_beam PUBLIC peribeam_core peribeam_geometry)
