add_library(peribeam_test_support STATIC test_support.cpp meshes.cpp)
target_include_directories(peribeam_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(peribeam_test_support PUBLIC peribeam_plugins peribeam_geometry peribeam_core GTest::gtest)
target_compile_definitions(peribeam_test_support PUBLIC
  PERIBEAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PERIBEAM_BINARY="$<TARGET_FILE:peribeam>")
add_dependencies(peribeam_test_support peribeam)
