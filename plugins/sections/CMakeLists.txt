add_library(peribeam_sections STATIC
  sections.cpp section_common.cpp basic_shapes.cpp profiles.cpp outline_shapes.cpp import_shape.cpp)
target_link_libraries(peribeam_sections PUBLIC peribeam_core peribeam_geometry)
