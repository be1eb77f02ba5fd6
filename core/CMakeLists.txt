# The git commit of the build, rewritten only when it changes (cmake/git_commit.cmake).
set(PERIBEAM_GIT_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cpp)
add_custom_target(peribeam_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PERIBEAM_GIT_COMMIT_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${PERIBEAM_GIT_COMMIT_CPP}
  COMMENT "" VERBATIM)

add_library(peribeam_core STATIC
  error.cpp params.cpp registry.cpp scene.cpp material.cpp dof_map.cpp progress.cpp body.cpp model.cpp
  scene_validator.cpp scene_overrides.cpp scene_resolved_yaml.cpp
  assembly.cpp solver_checks.cpp cholmod_factor.cpp cholmod_solver.cpp umfpack_solver.cpp cg_solver.cpp auto_solver.cpp solver_choice.cpp cost_estimate.cpp elimination.cpp constrained_solve.cpp system_operator.cpp build_context.cpp files.cpp region_params.cpp
  lazy_module.cpp process_ranks.cpp object_factory.cpp stage_timer.cpp interrupt.cpp results.cpp run_result.cpp run.cpp kernel.cpp version.cpp
  ${PERIBEAM_GIT_COMMIT_CPP})
add_dependencies(peribeam_core peribeam_git_commit)
target_include_directories(peribeam_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(peribeam_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE yaml-cpp SuiteSparse::SuiteSparse)
# Position-independent: the modules (cmake/peribeam_module.cmake) link core's objects they need.
set_target_properties(peribeam_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Where the test programs of this build find the modules (core/lazy_module.hpp).
set_source_files_properties(lazy_module.cpp PROPERTIES COMPILE_DEFINITIONS "PERIBEAM_BUILD_MODULE_DIR=\"${PERIBEAM_MODULE_DIR}\"")
