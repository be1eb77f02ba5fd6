peribeam_test(unit_core unit
  core/test_params.cpp core/test_scene.cpp core/test_solvers.cpp core/test_assembly.cpp core/test_registry.cpp
  core/test_cli.cpp)
