add_executable(strata
  main.cpp
  clipping_flags.cpp
  number_flags.cpp
  render_command.cpp
  render_report.cpp
  sort_last_render.cpp
  path_render.cpp
  cluster_render.cpp
  cluster_exchange.cpp
  cluster_time_render.cpp
  cluster_volume.cpp
  cluster_agreement.cpp
  cluster_settings.cpp
  cluster_start.cpp
  frame_plan.cpp
  output_files.cpp
  view_outputs.cpp
  composite_command.cpp
  compare_command.cpp
  info_command.cpp
  bench_command.cpp
  bench_composite.cpp
  viewer/view_command.cpp
  viewer/path_recorder.cpp
  bench_composite_ranks.cpp
  bench_composite_model.cpp
  bench_composite_model_check.cpp
  bench_sweep.cpp
  bench_residency.cpp
  bench_sweep_scenes.cpp
  bench_sweep_metrics.cpp
  bench_sweep_outputs.cpp
  bench_sweep_plot.cpp
  error_estimate.cpp
  fault_injection.cpp
)
add_subdirectory(viewer)
target_link_libraries(strata PRIVATE strata_viewer strata_mpi strata_compositor strata_engine CLI11::CLI11)
# `bench sweep` finds its standard scenes (ml256, sparse, tf-bands, ct-head) in the repository.
target_compile_definitions(strata PRIVATE STRATA_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# The command is build/strata, as the README shows.
set_target_properties(strata PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
