# The `peribeam` command line. The ladder runner and the target-error choice are a library of their
# own so that their tests link them without the executable's main.
add_library(peribeam_tools STATIC bench.cpp accuracy.cpp)
target_include_directories(peribeam_tools PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(peribeam_tools PUBLIC peribeam_plugins peribeam_render peribeam_core yaml-cpp)
add_executable(peribeam main.cpp table.cpp huge_pages.cpp)
target_link_libraries(peribeam PRIVATE peribeam_tools peribeam_plugins peribeam_render peribeam_core yaml-cpp)
# An installed tree: bin/peribeam and its modules in lib/peribeam (core/lazy_module.hpp).
install(TARGETS peribeam RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
