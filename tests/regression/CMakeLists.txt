# Shipped scenes -> results.json against stored values.
peribeam_test(regression_scenes regression test_shipped_scenes.cpp)
