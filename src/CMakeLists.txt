# The engine's libraries, one per stage of a frame's data path, each depending only on those before it:
#   core -> partition -> composite -> io -> reference -> vk -> render;  mpi -> composite
# Headers are included as <strata/STAGE/NAME.hpp>; <strata/strata.hpp> includes the engine's API.
include(GNUInstallDirs)

# strata_library(NAME SOURCES... [PUBLIC libs...] [PRIVATE libs...]): a static library of stage NAME
# (the folder strata/NAME), exported as strata::NAME.
function(strata_library name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;PUBLIC;PRIVATE")
  list(TRANSFORM arg_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/strata/${name}/)
  add_library(strata_${name} STATIC ${arg_SOURCES})
  add_library(strata::${name} ALIAS strata_${name})
  set_target_properties(strata_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(strata_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(strata_${name} PUBLIC cxx_std_20)
  target_link_libraries(strata_${name} PUBLIC ${arg_PUBLIC} PRIVATE ${arg_PRIVATE})
  set_property(GLOBAL APPEND PROPERTY STRATA_LIBRARIES strata_${name})
endfunction()

strata_library(core
  SOURCES byte_size.cpp camera.cpp camera_path.cpp clipping.cpp host_memory.cpp image_difference.cpp preintegration.cpp ray_cast_setup.cpp
          stereo.cpp transfer_function.cpp version.cpp volume.cpp volume_generators.cpp
  PUBLIC glm::glm Threads::Threads)
target_compile_definitions(strata_core PRIVATE STRATA_VERSION="${PROJECT_VERSION}")

strata_library(partition
  SOURCES brick_emptiness.cpp brick_partition.cpp coarse_cost_grid.cpp macro_cells.cpp residency.cpp sample_levels.cpp
          screen_footprint.cpp transparency.cpp value_ranges.cpp visibility_order.cpp
  PUBLIC strata_core)

# strata::compositor: blending in visibility order and the sort-last strategies over a Communicator,
# for any renderer's partial images. No Vulkan, no file formats.
strata_library(composite
  SOURCES all_gather.cpp brick_tint.cpp communicator.cpp composite.cpp in_process_communicator.cpp over.cpp
          run_length_codec.cpp strategy_selector.cpp synthetic_layer.cpp
          strategies/exchange.cpp strategies/direct_send.cpp strategies/binary_swap.cpp strategies/radix_k.cpp
          strategies/tree.cpp strategies/select.cpp
          model/composite_model.cpp model/active_fractions.cpp model/calibration.cpp model/parameters.cpp
  PUBLIC strata_partition)

strata_library(io
  SOURCES camera_path_file.cpp checked_file.cpp coarse_rows_scan.cpp declared_volume.cpp default_scene.cpp dicom_reader.cpp
          exr_output.cpp file_series.cpp image_files.cpp input_file.cpp invesalius_reader.cpp metaimage_reader.cpp
          netcdf_classic_header.cpp netcdf_reader.cpp nifti_reader.cpp nrrd_reader.cpp partial_files.cpp patient_camera.cpp
          reader_support.cpp region_reader.cpp scene_checks.cpp scene_json.cpp scene_overrides.cpp sidecar_reader.cpp
          stereo_images.cpp strict_json.cpp volume_file.cpp volume_sequence.cpp voxel_decode.cpp voxel_stream.cpp
  PUBLIC strata_composite nlohmann_json::nlohmann_json
  PRIVATE PNG::PNG OpenEXR::OpenEXR ZLIB::ZLIB netCDF::netcdf strata_nifti gdcmMSFF)

strata_library(reference SOURCES reference_renderer.cpp exact_reference.cpp exact_pieces.cpp converged_reference.cpp
  PUBLIC strata_core PRIVATE strata_partition)

strata_library(vk
  SOURCES compute_pipeline.cpp device.cpp device_memory.cpp gpu_resources.cpp instance.cpp queue_selection.cpp swapchain.cpp
          transfer_queue.cpp vk_check.cpp
  PUBLIC Vulkan::Vulkan Threads::Threads)

add_subdirectory(strata/shaders)

strata_library(render
  SOURCES brick_assignment.cpp brick_dispatch.cpp brick_layout.cpp brick_scheduler.cpp brick_storage.cpp
          brick_texels.cpp device_fit.cpp device_lane.cpp device_pool.cpp gpu_compositor.cpp image_delivery.cpp
          multi_device_renderer.cpp occupancy_classifier.cpp pipeline_cache.cpp preflight.cpp ray_caster.cpp
          slot_bindings.cpp step_ring.cpp time_scheduler.cpp transfer_tables.cpp upload_progress.cpp
          worker_thread.cpp
          renderer.cpp tolerance.cpp views.cpp
  PUBLIC strata_io strata_reference strata_vk
  PRIVATE strata_shaders)

# The Open MPI adapter of Communicator, a library of its own (IceT's IceTMPI): the engine and the
# compositing strategies never see MPI.
find_package(MPI REQUIRED COMPONENTS CXX)
strata_library(mpi SOURCES mpi_communicator.cpp PUBLIC strata_composite MPI::MPI_CXX)

# strata::strata, the engine: every stage but MPI.
add_library(strata_engine INTERFACE)
add_library(strata::strata ALIAS strata_engine)
set_target_properties(strata_engine PROPERTIES EXPORT_NAME strata)
target_link_libraries(strata_engine INTERFACE strata_render)
# strata::compositor is the composite stage under the name the API documents.
add_library(strata_compositor INTERFACE)
add_library(strata::compositor ALIAS strata_compositor)
set_target_properties(strata_compositor PROPERTIES EXPORT_NAME compositor)
target_link_libraries(strata_compositor INTERFACE strata_composite)

# The C++ package (docs/api.md); a Python wheel holds the module alone.
if(NOT SKBUILD)
  include(${PROJECT_SOURCE_DIR}/cmake/Install.cmake)
endif()
