# The viewer of `strata view` (docs/viewer.md), a library so that tests can use its parts. GLFW is
# linked here only: nothing else in Strata knows the window system.
find_package(glfw3 3.3 REQUIRED)
add_library(strata_viewer STATIC
  cut_plane.cpp
  display_pixels.cpp
  frame_loop.cpp
  frame_timer.cpp
  orbit_controller.cpp
  presenter.cpp
  transfer_presets.cpp
  view_renderer.cpp
  window.cpp
  window_level.cpp
)
# Headers are included as "viewer/...", from apps/.
target_include_directories(strata_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(strata_viewer PUBLIC strata_compositor strata_engine PRIVATE glfw)
