#include "arrays.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include <strata/core/errors.hpp>

namespace strata::python {
namespace {

std::string dtype_name(nb::dlpack::dtype dtype) {
  const char* kind = dtype.code == uint8_t(nb::dlpack::dtype_code::Int)     ? "int"
                     : dtype.code == uint8_t(nb::dlpack::dtype_code::UInt)  ? "uint"
                     : dtype.code == uint8_t(nb::dlpack::dtype_code::Float) ? "float"
                     : dtype.code == uint8_t(nb::dlpack::dtype_code::Bool)  ? "bool"
                                                                              : "complex";
  return kind + std::to_string(int(dtype.bits));
}

VoxelType voxel_type_of(nb::dlpack::dtype dtype) {
  if (dtype == nb::dtype<std::uint8_t>()) return VoxelType::uint8;
  if (dtype == nb::dtype<std::int8_t>()) return VoxelType::int8;
  if (dtype == nb::dtype<std::uint16_t>()) return VoxelType::uint16;
  if (dtype == nb::dtype<std::int16_t>()) return VoxelType::int16;
  if (dtype == nb::dtype<float>()) return VoxelType::float32;
  throw InputError("volume: dtype " + dtype_name(dtype) +
                   " is not a voxel type Strata renders (" + kVoxelDtypes +
                   "); convert it with astype");
}

nb::dlpack::dtype dtype_of(VoxelType type) {
  switch (type) {
    case VoxelType::uint8: return nb::dtype<std::uint8_t>();
    case VoxelType::int8: return nb::dtype<std::int8_t>();
    case VoxelType::uint16: return nb::dtype<std::uint16_t>();
    case VoxelType::int16: return nb::dtype<std::int16_t>();
    case VoxelType::float32: return nb::dtype<float>();
  }
  throw std::logic_error("dtype_of: unknown voxel type");
}

bool c_contiguous(const AnyArray& array) {
  std::int64_t expected = 1;
  for (std::size_t axis = array.ndim(); axis-- > 0;) {
    if (array.shape(axis) != 1 && array.stride(axis) != expected) return false;
    expected *= std::int64_t(array.shape(axis));
  }
  return true;
}

template <class T>
nb::capsule owner_of(std::unique_ptr<T> object) {
  return nb::capsule(object.release(), [](void* p) noexcept { delete static_cast<T*>(p); });
}

}  // namespace

VoxelArray voxel_array(const AnyArray& array) {
  const VoxelType type = voxel_type_of(array.dtype());
  if (array.ndim() != 3)
    throw InputError("volume: a " + std::to_string(array.ndim()) +
                     "-D array; Strata renders 3-D arrays indexed [z][y][x]");
  if (array.size() == 0)
    throw InputError("volume: an empty array (shape " + std::to_string(array.shape(0)) + ", " +
                     std::to_string(array.shape(1)) + ", " + std::to_string(array.shape(2)) + ")");
  if (!c_contiguous(array)) throw InputError("volume: the array is not C-contiguous");
  for (std::size_t axis = 0; axis < 3; ++axis)
    if (array.shape(axis) > 65536)
      throw InputError("volume: shape[" + std::to_string(axis) + "] " + std::to_string(array.shape(axis)) +
                       " is above 65536");
  return {array.data(), glm::ivec3(int(array.shape(2)), int(array.shape(1)), int(array.shape(0))), type};
}

nb::object image_array(Image&& image) {
  auto owned = std::make_unique<Image>(std::move(image));
  float* pixels = reinterpret_cast<float*>(owned->pixels.data());
  const std::size_t shape[3] = {std::size_t(owned->height), std::size_t(owned->width), 4};
  nb::capsule owner = owner_of(std::move(owned));
  return nb::cast(nb::ndarray<nb::numpy, float>(pixels, 3, shape, owner));
}

Image image_of(const AnyArray& array, const char* what) {
  if (array.dtype() != nb::dtype<float>() || array.ndim() != 3 || array.shape(2) != 4)
    throw InputError(std::string(what) + ": expected a float32 array of shape (height, width, 4), got " +
                     dtype_name(array.dtype()) + " with " + std::to_string(array.ndim()) + " dimensions");
  Image image(int(array.shape(1)), int(array.shape(0)));
  const float* data = static_cast<const float*>(array.data());
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 4; ++c)
        image.at(x, y)[c] = data[y * array.stride(0) + x * array.stride(1) + c * array.stride(2)];
  return image;
}

nb::object volume_array(Volume&& volume) {
  if (volume.borrows()) throw std::logic_error("volume_array: the volume borrows its voxels");
  const glm::ivec3 dims = volume.held_dims();
  const nb::dlpack::dtype dtype = dtype_of(volume.type);
  auto owned = std::make_unique<Volume>(std::move(volume));
  void* voxels = owned->data.data();
  const std::size_t shape[3] = {std::size_t(dims.z), std::size_t(dims.y), std::size_t(dims.x)};
  nb::capsule owner = owner_of(std::move(owned));
  return nb::cast(nb::ndarray<nb::numpy>(voxels, 3, shape, owner, nullptr, dtype));
}

}  // namespace strata::python
