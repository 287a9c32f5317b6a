include(GoogleTest)

# Pure-CPU tests: math, scenes, volumes, files, the reference renderer.
add_executable(strata_unit_tests
  test_optics.cpp
  test_rays.cpp
  test_transfer_function.cpp
  test_scene.cpp
  test_volume.cpp
  test_image_files.cpp
  test_reference.cpp
  test_exact_reference.cpp
  test_over.cpp
  test_brick_tint.cpp
  test_brick_partition.cpp
  test_visibility_order.cpp
  test_degenerate_eyes.cpp
  test_partial_files.cpp
  test_strategies.cpp
  test_composite_model.cpp
  test_region_reader.cpp
  test_macro_cells.cpp
  test_transparency.cpp
  test_borrowed_volume.cpp
  test_value_ranges.cpp
  test_sample_levels.cpp
  test_clipping.cpp
  test_camera_path.cpp
)
target_link_libraries(strata_unit_tests PRIVATE strata_compositor strata_engine PNG::PNG GTest::gtest_main)
target_compile_definitions(strata_unit_tests PRIVATE STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(strata_unit_tests DISCOVERY_TIMEOUT 60)

# Vulkan tests on lavapipe. The validation layer (synchronization validation on) runs in every one and
# any message fails the test (see vulkan_test_support.hpp); a missing device is a failure, not a skip.
add_executable(strata_vulkan_tests
  vulkan_test_support.cpp
  test_vulkan_context.cpp
  test_analytic_box.cpp
  test_gpu_vs_reference.cpp
  test_multi_device.cpp
  test_stereo.cpp
  test_gpu_compositor.cpp
  test_hard_cases.cpp
  test_time_varying.cpp
  test_queue_selection.cpp
  test_skipping.cpp
  test_shading.cpp
  test_preintegration.cpp
  test_cubic_filter.cpp
  test_optics_gpu.cpp
  test_renderer.cpp
  test_render_control.cpp
  test_borrowed_volume_gpu.cpp
  test_interop.cpp
  test_tolerance.cpp
  test_adaptive_sampling.cpp
  test_clipping_gpu.cpp
  test_device_budget.cpp
)
target_link_libraries(strata_vulkan_tests PRIVATE strata_compositor strata_engine GTest::gtest_main)
target_compile_definitions(strata_vulkan_tests PRIVATE STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(strata_vulkan_tests DISCOVERY_TIMEOUT 120
  PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 600)

# Volume file readers against hand-made and library-written fixtures, and bad input (CPU only); and the
# real datasets (RealData.*, rendered on lavapipe with validation on), which need scripts/fetch-data
# first: the fetch_real_data fixture runs it, and a fetch that fails fails the tests instead of skipping.
add_executable(strata_volume_file_tests
  vulkan_test_support.cpp
  test_volume_files.cpp
  test_intensity.cpp
  test_dicom.cpp
  test_hostile_inputs.cpp
  test_real_datasets.cpp
)
target_link_libraries(strata_volume_file_tests PRIVATE strata_engine ZLIB::ZLIB netCDF::netcdf strata_nifti gdcmMSFF
                      GTest::gtest_main)
# The DICOM files of tests/data-requirements.txt, which scripts/setup.sh installs into build/python-env
# (the source tree's build/, so that build-asan/ finds them too).
file(GLOB STRATA_PYDICOM_DATA LIST_DIRECTORIES true
     "${PROJECT_SOURCE_DIR}/build/python-env/lib/python3*/site-packages/data_store/data")
target_compile_definitions(strata_volume_file_tests PRIVATE STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           STRATA_PYDICOM_DATA="${STRATA_PYDICOM_DATA}")
gtest_discover_tests(strata_volume_file_tests TEST_FILTER "-RealData.*" DISCOVERY_TIMEOUT 60)
gtest_discover_tests(strata_volume_file_tests TEST_FILTER "RealData.*" DISCOVERY_TIMEOUT 60
  PROPERTIES FIXTURES_REQUIRED real_data ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 600)
add_test(NAME fetch_real_data COMMAND ${PROJECT_SOURCE_DIR}/scripts/fetch-data ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(fetch_real_data PROPERTIES FIXTURES_SETUP real_data TIMEOUT 600)

# The command line, end to end.
add_test(NAME cli_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.sh $<TARGET_FILE:strata>
         ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(cli_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 600)

# Sort-last with the eye exactly on split planes (devices, time partition, stereo, MPI ranks).
add_test(NAME sort_last_order_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sort_last_order_tests.sh $<TARGET_FILE:strata>
         ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(sort_last_order_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 600)

# Injected device failures (STRATA_FAULT): device 0 with GPU blending, several devices, bad lists.
add_test(NAME fault_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_tests.sh $<TARGET_FILE:strata>
         ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(fault_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 300)

# `strata bench sweep` (a tiny sweep) and `strata render --stats --error-estimate`, end to end with
# validation on: the files exist, parse, and hold sane numbers.
add_executable(strata_accuracy_command_tests test_accuracy_commands.cpp)
target_link_libraries(strata_accuracy_command_tests PRIVATE strata_engine GTest::gtest_main)
target_compile_definitions(strata_accuracy_command_tests PRIVATE STRATA_BINARY="$<TARGET_FILE:strata>"
                           STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(strata_accuracy_command_tests strata)
gtest_discover_tests(strata_accuracy_command_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 60)

# How cluster ranks stop together and name the setting they disagree on, on in-process ranks (CPU).
add_executable(strata_cluster_tests test_cluster_agreement.cpp ${PROJECT_SOURCE_DIR}/apps/cluster_agreement.cpp
               ${PROJECT_SOURCE_DIR}/apps/cluster_settings.cpp)
target_include_directories(strata_cluster_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(strata_cluster_tests PRIVATE strata_compositor strata_engine CLI11::CLI11 GTest::gtest_main)
gtest_discover_tests(strata_cluster_tests DISCOVERY_TIMEOUT 60)

# NaN and Inf: every image comparison fails on them and no writer stores them (CPU), and `strata
# compare`, `composite` and `bench sweep` given such images, end to end with validation on.
add_executable(strata_numerics_tests test_finite_images.cpp test_numerics_commands.cpp)
target_link_libraries(strata_numerics_tests PRIVATE strata_compositor strata_engine OpenEXR::OpenEXR GTest::gtest_main)
target_compile_definitions(strata_numerics_tests PRIVATE STRATA_BINARY="$<TARGET_FILE:strata>"
                           STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(strata_numerics_tests strata)
gtest_discover_tests(strata_numerics_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 120)

# The numbers a scene hands the renderer, end to end: out-of-range values refused, the largest renders.
add_test(NAME numerics_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/numerics_tests.sh $<TARGET_FILE:strata>)
set_tests_properties(numerics_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 300)

# Time-varying volumes end to end: patterns of files, the blobs generator, residency modes, bad input.
add_test(NAME time_varying_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/time_varying_tests.sh $<TARGET_FILE:strata>)
set_tests_properties(time_varying_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 300)

# Camera paths end to end at 32 x 32: a 3-frame movie against renders of its keyframes, stereo, bad input.
add_test(NAME path_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/path_tests.sh $<TARGET_FILE:strata>)
set_tests_properties(path_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 120)

# Lavapipe as a GPU with a copy engine (docs/copy-engine.md): the queue-family shim under validation,
# the layer order the loader built, images equal to those without it, and a dropped release caught.
add_test(NAME copy_engine_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/copy_engine_tests.sh $<TARGET_FILE:strata>
                                        ${CMAKE_BINARY_DIR})
set_tests_properties(copy_engine_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 300)

# Hostile input end to end: non-files, gzip bombs, declared sizes, unrepresentable numbers, strict JSON
# and flags; every command under a time bound, so that a regression fails instead of hanging.
add_test(NAME input_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/input_tests.sh $<TARGET_FILE:strata>)
set_tests_properties(input_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 300)

# The cluster renderer under mpirun on this machine: every rank count and strategy against one device.
add_test(NAME mpi_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_tests.sh $<TARGET_FILE:strata>)
set_tests_properties(mpi_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 900)
# The cluster renderer when some ranks fail or disagree: every rank stops, each run time-bounded.
add_test(NAME mpi_failure_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_failure_tests.sh $<TARGET_FILE:strata>
         ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(mpi_failure_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 600)

# The viewer: its host-side parts (CPU), and `strata view` end to end under Xvfb with validation on
# (viewer_tests.sh; it fails when xvfb-run is missing). png_diff compares its 8-bit screenshots.
add_executable(strata_viewer_tests test_viewer_parts.cpp test_window_level.cpp)
target_link_libraries(strata_viewer_tests PRIVATE strata_viewer GTest::gtest_main)
gtest_discover_tests(strata_viewer_tests DISCOVERY_TIMEOUT 60)
add_executable(png_diff png_diff.cpp)
target_link_libraries(png_diff PRIVATE strata_engine)
add_test(NAME viewer_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewer_tests.sh $<TARGET_FILE:strata>
         $<TARGET_FILE:png_diff>)
set_tests_properties(viewer_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 600)

# The pictures of docs/images/, which CI does not remake (that takes the real datasets and minutes):
# scripts/make-images parses, and every picture it makes is there, within its size budget, alone.
add_test(NAME make_images_parses COMMAND bash -n ${PROJECT_SOURCE_DIR}/scripts/make-images)
add_test(NAME make_images_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/make-images --check --quiet)

# The real datasets with --devices 4 against one device.
add_test(NAME real_data_devices COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/real_data_devices.sh $<TARGET_FILE:strata>
         ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(real_data_devices PROPERTIES FIXTURES_REQUIRED real_data ENVIRONMENT "STRATA_VALIDATION=1"
                     TIMEOUT 600)

# Checked writes and the output set (apps/output_files.cpp) on /dev/full and in temporary folders, and
# the command's outputs on full disks (a file size limit always; a small tmpfs where unshare works).
add_executable(strata_output_file_tests test_output_files.cpp test_byte_size.cpp ${PROJECT_SOURCE_DIR}/apps/output_files.cpp)
target_include_directories(strata_output_file_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(strata_output_file_tests PRIVATE strata_engine GTest::gtest_main)
gtest_discover_tests(strata_output_file_tests DISCOVERY_TIMEOUT 60)
add_test(NAME output_files_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/output_files_tests.sh $<TARGET_FILE:strata>)
set_tests_properties(output_files_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 300)

# The installed package: cmake --install into a temporary prefix, the examples built against it from
# outside the tree and run (the compositor example must link no Vulkan).
add_test(NAME install_tests COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_tests.sh ${CMAKE_BINARY_DIR}
         ${PROJECT_SOURCE_DIR} $<TARGET_FILE:strata>)
set_tests_properties(install_tests PROPERTIES ENVIRONMENT "STRATA_VALIDATION=1" TIMEOUT 900)

# The Python module (python/tests, pytest in scripts/setup.sh's virtual environment): the same scenes
# through strata.render and `strata render`, compared bit for bit; bad input; the GIL released.
if(STRATA_PYTHON)
  add_test(NAME python_tests
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "STRATA_VALIDATION=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;STRATA_COMMAND=$<TARGET_FILE:strata>"
    TIMEOUT 600)
endif()
