# Blending of premultiplied partial images in visibility order.
add_library(strata_compositor STATIC
  over.cpp
  visibility_order.cpp
  composite.cpp
  communicator.cpp
  all_gather.cpp
  in_process_communicator.cpp
  partial_codec.cpp
  direct_send.cpp
  gpu_compositor.cpp
  partial_files.cpp
  run_length_codec.cpp
  strategies/exchange.cpp
  strategies/direct_send.cpp
  strategies/binary_swap.cpp
  strategies/radix_k.cpp
  strategies/tree.cpp
  strategies/select.cpp
  strategy_selector.cpp
  synthetic_layer.cpp
)
target_include_directories(strata_compositor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_CURRENT_SOURCE_DIR}/strategies)
target_link_libraries(strata_compositor PUBLIC strata_engine)

# The Open MPI adapter of Communicator, a library of its own (IceT's IceTMPI): the engine and the
# compositing strategies never see MPI.
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(strata_mpi STATIC mpi_communicator.cpp)
target_link_libraries(strata_mpi PUBLIC strata_compositor MPI::MPI_CXX)
