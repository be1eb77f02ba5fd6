add_subdirectory(common)
add_subdirectory(spring_chain)

# The list of built-in plugins: adding one is a folder above and a line in builtin.cpp.
add_library(peribeam_plugins STATIC builtin.cpp)
target_link_libraries(peribeam_plugins PUBLIC peribeam_core
  PRIVATE peribeam_common peribeam_spring_chain)
