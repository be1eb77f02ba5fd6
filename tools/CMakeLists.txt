# The `peribeam` command line.
add_executable(peribeam main.cpp table.cpp bench.cpp accuracy.cpp huge_pages.cpp)
target_link_libraries(peribeam PRIVATE peribeam_plugins peribeam_render peribeam_core yaml-cpp)
# An installed tree: bin/peribeam and its modules in lib/peribeam (core/lazy_module.hpp).
install(TARGETS peribeam RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
