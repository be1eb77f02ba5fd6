# Shipped scenes -> results.json against stored values.
peribeam_test(regression_scenes regression test_shipped_scenes.cpp)
# Every shipped scene and ladder model of the baseline (tests/regression/expected/baseline.json,
# recorded by baseline.py) that runs in under a few seconds: DOF counts and solver statistics
# exactly, displacements and frequencies to 1e-12, one thread; and the cost estimate's peak memory
# within 1.5x of the measured peak (--estimates). The heavy cases are checked by
# `python3 tests/regression/baseline.py check build/tools/peribeam tests/regression/expected/baseline.json`.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(PERIBEAM_BASELINE_HEAVY
  "pd_block/CG 50" "pd_block/CG 100" "pd_block/CG 201" "pd_block/CG-bond 50" "pd_block/CG-bond 100"
  "pd_block/CG-bond 201" "pd_block/Matrix-free 100" "pd_block/Matrix-free 201" "pd_block/CHOLMOD 50" "pd_block/CHOLMOD 100" "ibeam/L16 ×2" "ibeam/L16 ×3" "ibeam/L9 ×4"
  "square_cantilever/L16 4×4 40 B4" "pd_cantilever/Δx=1 δ/Δx=3" "pd_cantilever/Δx=1 δ/Δx=4" "pd_cantilever/Δx=0.5"
  "scene/pd_notched_block" "scene/pd_ibeam_block" "scene/ibeam_l9_pd_modal")
set(PERIBEAM_BASELINE_ARGS)
foreach(c ${PERIBEAM_BASELINE_HEAVY})
  list(APPEND PERIBEAM_BASELINE_ARGS --exclude "${c}")
endforeach()
add_test(NAME Regression.BaselineOfEveryQuickSceneAndLadderModel
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/regression/baseline.py check $<TARGET_FILE:peribeam>
                 ${PROJECT_SOURCE_DIR}/tests/regression/expected/baseline.json --skip-slow --estimates ${PERIBEAM_BASELINE_ARGS})
set_tests_properties(Regression.BaselineOfEveryQuickSceneAndLadderModel PROPERTIES LABELS regression TIMEOUT 900)
