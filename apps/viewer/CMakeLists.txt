# The viewer of `strata view` (docs/viewer.md), a library so that tests can use its parts. GLFW is
# linked here only: nothing else in Strata knows the window system.
find_package(glfw3 3.3 REQUIRED)
# Dear ImGui from Debian's libimgui-dev: a static library with the GLFW and Vulkan backends compiled
# in (headers under /usr/include/imgui, backends/ among them); it needs stb, which its .pc names.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
add_library(strata_viewer STATIC
  cut_plane.cpp
  display_pixels.cpp
  frame_loop.cpp
  frame_timer.cpp
  orbit_controller.cpp
  overlay.cpp
  presenter.cpp
  transfer_presets.cpp
  view_renderer.cpp
  window.cpp
  window_level.cpp
)
# Headers are included as "viewer/...", from apps/.
target_include_directories(strata_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(strata_viewer PUBLIC strata_compositor strata_engine PRIVATE glfw PkgConfig::IMGUI Vulkan::Vulkan)
