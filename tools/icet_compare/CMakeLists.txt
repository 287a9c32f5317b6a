# strata_icet_compare (docs/cluster.md): Strata's compositing strategies beside IceT's, linked against
# the IceT that ParaView ships. STRATA_ICET_DIR is the prefix that holds include/paraview-X.Y/vtkicet
# (Debian: paraview-dev) and lib/<multiarch>/libvtkIceT*-pvX.Y.so (Debian: paraview).
file(GLOB icet_header_dirs "${STRATA_ICET_DIR}/include/paraview-*/vtkicet/src/include")
find_path(STRATA_ICET_INCLUDE_DIR IceTMPI.h HINTS ${icet_header_dirs} NO_DEFAULT_PATH REQUIRED)
# ParaView suffixes its VTK libraries with its version (libvtkIceTCore-pv5.11.so).
string(REGEX MATCH "paraview-([0-9]+\\.[0-9]+)" _ "${STRATA_ICET_INCLUDE_DIR}")
set(icet_suffix "-pv${CMAKE_MATCH_1}")
set(icet_lib_dirs "${STRATA_ICET_DIR}/lib/${CMAKE_LIBRARY_ARCHITECTURE}" "${STRATA_ICET_DIR}/lib")
find_library(STRATA_ICET_CORE_LIBRARY vtkIceTCore${icet_suffix} HINTS ${icet_lib_dirs} NO_DEFAULT_PATH
             REQUIRED)
find_library(STRATA_ICET_MPI_LIBRARY vtkIceTMPI${icet_suffix} HINTS ${icet_lib_dirs} NO_DEFAULT_PATH REQUIRED)
message(STATUS "IceT for strata_icet_compare: ${STRATA_ICET_INCLUDE_DIR}, ${STRATA_ICET_CORE_LIBRARY}")

add_executable(strata_icet_compare main.cpp icet_compositor.cpp blend_convention.cpp)
target_include_directories(strata_icet_compare SYSTEM PRIVATE ${STRATA_ICET_INCLUDE_DIR})
# MPI comes with strata_mpi. Both IceT libraries by full path: the build tree's RUNPATH then finds
# them outside the loader's default directories (an extracted .deb), and IceTMPI's need for IceTCore
# is met by the same copy.
target_link_libraries(strata_icet_compare PRIVATE strata_mpi strata_compositor CLI11::CLI11
                      ${STRATA_ICET_MPI_LIBRARY} ${STRATA_ICET_CORE_LIBRARY})
set_target_properties(strata_icet_compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
