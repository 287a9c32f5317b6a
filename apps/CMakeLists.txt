add_executable(strata
  main.cpp
  render_command.cpp
  render_report.cpp
  sort_last_render.cpp
  cluster_render.cpp
  view_outputs.cpp
  composite_command.cpp
  compare_command.cpp
  info_command.cpp
  bench_command.cpp
  bench_composite.cpp
  viewer/view_command.cpp
  bench_composite_ranks.cpp
)
add_subdirectory(viewer)
target_link_libraries(strata PRIVATE strata_viewer strata_mpi strata_compositor strata_engine CLI11::CLI11)
# The command is build/strata, as the README shows.
set_target_properties(strata PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
