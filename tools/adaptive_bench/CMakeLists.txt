# Adaptive sampling's measurements (docs/optics.md): not a test, nothing timed in CI.
add_executable(strata_adaptive_bench main.cpp)
target_link_libraries(strata_adaptive_bench PRIVATE strata_engine)
