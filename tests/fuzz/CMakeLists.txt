# libFuzzer target for the scene parser; configured only with -DPERIBEAM_FUZZ=ON and clang
# (tools/scripts/fuzz.sh sets up build-fuzz).
add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE peribeam_plugins peribeam_core)
target_compile_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
