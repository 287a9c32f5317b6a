#pragma once
// Strata's engine API (docs/api.md), all of it: link strata::strata.
//
//   strata::Volume, VolumeSequence       the data: a file's, generated, or the application's memory
//   strata::TransferFunction, Camera,    what a frame shows (View: camera, stereo, size, settings)
//   StereoSettings, RenderSettings
//   CameraPath, path_at                  keyframed cameras for movies, interpolated
//   strata::vk::Instance                 the Vulkan instance the devices come from
//   strata::Renderer                     a frame on N logical devices, composited in visibility order
//                                        on the host, on a device, or across ranks (Communicator)
//   strata::render_reference             the CPU double-precision reference on a sample lattice
//   strata::render_exact_reference       the continuous integral, with an error bound per pixel
//   strata::render_converged_reference   the reference errors are measured against (exact where it applies)
//   strata::choose_for_tolerance         the cheapest settings for an RMSE budget (render.tolerance)
//   load_scene_file, write_exr, ...      scene and image files
//
// Errors: strata::InputError (bad input), strata::Cancelled, strata::VulkanError and its
// DeviceLost and OutOfDeviceMemory. Compositing alone, with no Vulkan: <strata/compositor.hpp>
// and strata::compositor. The MPI Communicator: <strata/mpi.hpp> and strata::mpi.
#include "strata/compositor.hpp"
#include "strata/core/camera.hpp"
#include "strata/core/camera_path.hpp"
#include "strata/core/errors.hpp"
#include "strata/core/image.hpp"
#include "strata/core/image_difference.hpp"
#include "strata/core/scene.hpp"
#include "strata/core/stereo.hpp"
#include "strata/core/transfer_function.hpp"
#include "strata/core/version.hpp"
#include "strata/core/volume.hpp"
#include "strata/core/volume_generators.hpp"
#include "strata/io/camera_path_file.hpp"
#include "strata/io/image_files.hpp"
#include "strata/io/scene_file.hpp"
#include "strata/io/scene_overrides.hpp"
#include "strata/io/stereo_images.hpp"
#include "strata/io/volume_sequence.hpp"
#include "strata/reference/converged_reference.hpp"
#include "strata/reference/exact_reference.hpp"
#include "strata/reference/reference_renderer.hpp"
#include "strata/render/preflight.hpp"
#include "strata/render/renderer.hpp"
#include "strata/render/tolerance.hpp"
#include "strata/render/views.hpp"
#include "strata/vk/instance.hpp"
#include "strata/vk/vk_check.hpp"
