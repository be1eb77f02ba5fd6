# Benchmark programs: plain executables that print their numbers (not ctest tests).
add_executable(bench_pd_block bench_pd_block.cpp)
target_link_libraries(bench_pd_block PRIVATE peribeam_osb_pd peribeam_geometry peribeam_core)
