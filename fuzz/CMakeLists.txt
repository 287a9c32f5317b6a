# libFuzzer targets, one per volume file reader (docs/formats.md; fuzz/run builds and runs them). Built
# only with -DSTRATA_FUZZ=ON and clang: every library is compiled with the fuzzer's coverage,
# AddressSanitizer and UndefinedBehaviorSanitizer; a target links the io stage (and core), no Vulkan.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STRATA_FUZZ=ON needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# The sanitizers and the fuzzer's coverage are on for every target of this build (the root
# CMakeLists.txt adds STRATA_FUZZ_FLAGS before the libraries); a fuzz target links the io stage only.
foreach(reader nrrd nifti metaimage netcdf invesalius plist sidecar dicom)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE strata_io)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer ${STRATA_FUZZ_FLAGS})
endforeach()
