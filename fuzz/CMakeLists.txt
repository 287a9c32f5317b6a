# libFuzzer targets, one per volume file reader (docs/formats.md; fuzz/run builds and runs them). Built
# only with -DSTRATA_FUZZ=ON and clang: the readers are compiled here again with the fuzzer's coverage,
# AddressSanitizer and UndefinedBehaviorSanitizer, without the rest of the engine (no Vulkan, no shaders).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STRATA_FUZZ=ON needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
file(GLOB reader_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/engine/volume_files/*.cpp)
# What the readers use from engine/ beside them: opening inputs, strict JSON (sidecars), host memory
# and the sizes its messages print.
set(reader_support_sources volume.cpp input_file.cpp strict_json.cpp host_memory.cpp byte_size.cpp)
list(TRANSFORM reader_support_sources PREPEND ${PROJECT_SOURCE_DIR}/engine/)
add_library(strata_fuzz_readers STATIC ${reader_sources} ${reader_support_sources})
# scene.hpp reaches shaders/rays.h through camera.hpp; only the header is needed.
target_include_directories(strata_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(strata_fuzz_readers PUBLIC glm::glm nlohmann_json::nlohmann_json ZLIB::ZLIB netCDF::netcdf strata_nifti)
target_compile_options(strata_fuzz_readers PUBLIC -fsanitize=fuzzer-no-link ${sanitizers})

foreach(reader nrrd nifti metaimage netcdf invesalius plist sidecar)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE strata_fuzz_readers)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer ${sanitizers})
endforeach()
