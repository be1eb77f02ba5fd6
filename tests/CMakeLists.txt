include(GoogleTest)

# peribeam_test(NAME LABEL src...): one GoogleTest executable, its tests discovered with a label
# (unit: each < 1 s; verification: physics against independent references; regression: scene ->
# results.json against stored values).
function(peribeam_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE peribeam_test_support GTest::gtest_main)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(verification)
add_subdirectory(regression)
