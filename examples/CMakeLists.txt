# Strata's examples, a project of their own: built against an installed Strata (find_package), never
# against the build tree, as another project would (tests/install_tests.sh builds and runs them):
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.25)
project(strata_examples LANGUAGES CXX)

find_package(Strata 0.2 REQUIRED)

# 1. An array the application owns, rendered on the devices to an EXR.
add_executable(render_array render_array.cpp)
target_link_libraries(render_array PRIVATE strata::strata)

# 2. The application's own RGBA layers composited in visibility order: the compositor alone, no Vulkan.
add_executable(composite_layers composite_layers.cpp)
target_link_libraries(composite_layers PRIVATE strata::compositor)

# 3. One frame across MPI ranks (mpirun -np R render_ranks out.exr).
add_executable(render_ranks render_ranks.cpp)
target_link_libraries(render_ranks PRIVATE strata::strata strata::mpi)
