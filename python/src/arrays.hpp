#pragma once
// NumPy arrays in and out of the engine, without copies: a C-ordered 3-D array lent as a scene's
// voxels, an engine image or volume handed to NumPy with its memory (the array keeps it alive).
// Called with the GIL held.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <strata/core/image.hpp>
#include <strata/core/volume.hpp>
#include <strata/io/scene_file.hpp>

namespace strata::python {

namespace nb = nanobind;
using AnyArray = nb::ndarray<nb::ro, nb::device::cpu>;

// The dtypes voxel_array takes, for messages (the Python side refuses what NumPy cannot even lend).
inline constexpr const char* kVoxelDtypes = "uint8, int8, uint16, int16, float32";

// The voxels of `array` ([z][y][x], C order, uint8, uint16, int16 or float32), borrowed. Throws
// InputError "volume: ..." for another dtype, a shape that is not 3-D or is empty, or a layout that
// is not C-contiguous (the Python side makes it so first).
VoxelArray voxel_array(const AnyArray& array);

// A float32 (H, W, 4) array that owns `image`'s pixels.
nb::object image_array(Image&& image);
// An image's pixels copied from a float32 (H, W, 4) array of any layout. Throws InputError naming
// `what` for another dtype or shape.
Image image_of(const AnyArray& array, const char* what);

// A [z][y][x] array of the volume's voxel type that owns (or, for a borrowing volume, references
// `owner` and) its voxels.
nb::object volume_array(Volume&& volume);

}  // namespace strata::python
