add_library(peribeam_core STATIC
  error.cpp params.cpp registry.cpp scene.cpp material.cpp dof_map.cpp progress.cpp
  assembly.cpp solvers.cpp constrained_solve.cpp build_context.cpp files.cpp kernel.cpp region_params.cpp)
target_include_directories(peribeam_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(peribeam_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE yaml-cpp SuiteSparse::SuiteSparse)
