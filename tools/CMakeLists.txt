add_executable(peribeam main.cpp)
target_link_libraries(peribeam PRIVATE peribeam_plugins peribeam_core)
