add_library(peribeam_common STATIC common.cpp)
target_link_libraries(peribeam_common PUBLIC peribeam_core)
