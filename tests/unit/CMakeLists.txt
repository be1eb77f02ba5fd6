add_executable(unit_core core/test_params.cpp)
target_link_libraries(unit_core PRIVATE peribeam_plugins peribeam_core GTest::gtest_main)
gtest_discover_tests(unit_core PROPERTIES LABELS unit)
