cmake_minimum_required(VERSION 3.25)
project(strata VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# The Python package (python/, docs/python.md): on in scripts/setup.sh's build, and under pip
# (scikit-build-core sets SKBUILD), where only the engine and the module are built.
if(SKBUILD)
  set(STRATA_PYTHON ON)
  set(STRATA_PROGRAMS OFF)
endif()
option(STRATA_PYTHON "Build the strata Python module (needs nanobind in the Python that CMake finds)" OFF)
option(STRATA_PROGRAMS "Build the strata command, the viewer, the tests and the tools" ON)

find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(STRATA_PROGRAMS)
  find_package(CLI11 REQUIRED)
  find_package(GTest REQUIRED)
endif()
find_package(PNG REQUIRED)
find_package(OpenEXR 3 REQUIRED CONFIG)
find_package(Threads REQUIRED)
# Volume file formats (src/strata/io/): zlib for gzip and zlib streams, the NetCDF C library, and
# niftilib. Debian's NIFTIConfig.cmake names files that its packages do not install (/usr/lib/libznz.so.3.0.0),
# so NIfTI is found by its header and libraries instead.
find_package(ZLIB REQUIRED)
find_package(netCDF REQUIRED CONFIG)
# DICOM: GDCM parses the files and decodes their transfer syntaxes (docs/formats.md says why GDCM).
find_package(GDCM REQUIRED CONFIG)
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(NIFTI_ZNZ_LIBRARY znz REQUIRED)
add_library(strata_nifti INTERFACE)
target_include_directories(strata_nifti SYSTEM INTERFACE ${NIFTI_INCLUDE_DIR})
target_link_libraries(strata_nifti INTERFACE ${NIFTI2_LIBRARY} ${NIFTI_ZNZ_LIBRARY} ZLIB::ZLIB m)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)

include(cmake/Shaders.cmake)
option(STRATA_FUZZ "Build the libFuzzer targets of the volume file readers (clang only)" OFF)
if(STRATA_FUZZ)
  set(STRATA_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(-fsanitize=fuzzer-no-link ${STRATA_FUZZ_FLAGS})
endif()
add_subdirectory(src)
if(STRATA_PYTHON)
  add_subdirectory(python)
endif()
if(NOT STRATA_PROGRAMS)
  return()
endif()
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)

# libFuzzer targets for the volume file readers (docs/formats.md; fuzz/run builds and runs them), in a
# separate build with clang:
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSTRATA_FUZZ=ON
if(STRATA_FUZZ)
  add_subdirectory(fuzz)
endif()

# The VTK comparison's file helper (tools/peer_vtk): small, and built always so that it cannot rot.
add_subdirectory(tools/peer_vtk)
# The test-only queue-family shim and its fault layer (docs/copy-engine.md): lavapipe as a GPU with a
# copy engine, so that the transfer-family path runs under validation.
add_subdirectory(tools/queue_family_shim)
# Adaptive sampling's frame times, samples and errors (docs/optics.md).
add_subdirectory(tools/adaptive_bench)

# The IceT comparison harness (tools/icet_compare, docs/cluster.md), off by default so that no build
# needs IceT: -DSTRATA_ICET_DIR=/usr with Debian's paraview-dev installed, or the prefix of its
# extracted .debs (/tmp/pv/usr).
set(STRATA_ICET_DIR "" CACHE PATH "Prefix of ParaView's IceT, to build strata_icet_compare (empty: not built)")
if(STRATA_ICET_DIR)
  add_subdirectory(tools/icet_compare)
endif()
