# The engine: scene, volumes, the optical model's C++ side, the reference renderer, image files, and
# the Vulkan layer (vulkan/) that ray casts on one logical device.
add_library(strata_engine STATIC
  brick_emptiness.cpp
  brick_partition.cpp
  macro_cells.cpp
  preflight.cpp
  preintegration.cpp
  byte_size.cpp
  camera.cpp
  checked_file.cpp
  coarse_cost_grid.cpp
  declared_volume.cpp
  default_scene.cpp
  device_fit.cpp
  exr_output.cpp
  host_memory.cpp
  image_difference.cpp
  image_files.cpp
  input_file.cpp
  ray_cast_setup.cpp
  reference_renderer.cpp
  screen_footprint.cpp
  stereo.cpp
  stereo_images.cpp
  strict_json.cpp
  multi_device_renderer.cpp
  raw_volume_file.cpp
  residency.cpp
  scene_checks.cpp
  scene_json.cpp
  transfer_function.cpp
  transparency.cpp
  volume.cpp
  volume_generators.cpp
  volume_sequence.cpp
  volume_files/file_series.cpp
  volume_files/invesalius_reader.cpp
  volume_files/metaimage_reader.cpp
  volume_files/netcdf_classic_header.cpp
  volume_files/netcdf_reader.cpp
  volume_files/nifti_reader.cpp
  volume_files/nrrd_reader.cpp
  volume_files/reader_support.cpp
  volume_files/region_reader.cpp
  volume_files/sidecar_reader.cpp
  volume_files/voxel_decode.cpp
  volume_files/voxel_stream.cpp
  volume_files/volume_file.cpp
  vulkan/vk_check.cpp
  vulkan/instance.cpp
  vulkan/device.cpp
  vulkan/queue_selection.cpp
  vulkan/transfer_queue.cpp
  vulkan/gpu_resources.cpp
  vulkan/compute_pipeline.cpp
  vulkan/brick_texels.cpp
  vulkan/ray_caster.cpp
  vulkan/swapchain.cpp
)
target_include_directories(strata_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata_engine
  PUBLIC strata_shaders glm::glm nlohmann_json::nlohmann_json Vulkan::Vulkan Threads::Threads
  PRIVATE PNG::PNG OpenEXR::OpenEXR ZLIB::ZLIB netCDF::netcdf strata_nifti)
