# Blending of premultiplied partial images in visibility order.
add_library(strata_compositor STATIC
  over.cpp
  visibility_order.cpp
  composite.cpp
  communicator.cpp
  in_process_communicator.cpp
  partial_codec.cpp
  direct_send.cpp
  gpu_compositor.cpp
  partial_files.cpp
)
target_include_directories(strata_compositor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata_compositor PUBLIC strata_engine)
