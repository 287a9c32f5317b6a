// strata._strata, the compiled half of the `strata` Python package (python/strata/__init__.py is the
// other): thin calls into the engine's public API. Every rule (scene keys, overrides, value maps, the
// reference's kind, image differences, PNG encoding) is the engine's; this file only converts.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include <nanobind/nanobind.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <strata/io/input_file.hpp>
#include <strata/io/strict_json.hpp>
#include <strata/io/volume_file.hpp>

#include "arrays.hpp"
#include "scene_renderer.hpp"
#include "scenes.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace strata::python {
namespace {

using OptionalInt = std::optional<int>;
using OptionalDouble = std::optional<double>;
using OptionalString = std::optional<std::string>;

SceneOverrides overrides_of(OptionalInt width, OptionalInt height, OptionalDouble step, OptionalDouble tolerance) {
  SceneOverrides o;
  o.width = width;
  o.height = height;
  o.step = step;
  o.tolerance = tolerance;
  return o;
}

// The scene file's JSON, strictly parsed (a key twice, trailing bytes), for the Python side to hold.
std::string scene_file_text(const std::string& path) {
  return parse_strict_json(read_input_file(path, path, "scene file"), path).dump();
}

nb::dict reference(const std::string& json, const std::string& origin, std::optional<AnyArray> volume,
                   OptionalInt width, OptionalInt height, OptionalString stereo, const std::string& kind_name) {
  SceneRequest request{json, origin, std::move(volume), overrides_of(width, height, std::nullopt, std::nullopt),
                       stereo};
  Scene scene = prepared_scene(request);
  const ReferenceKind kind = parse_reference_kind(kind_name, "kind=");
  const SettingNames names = setting_names(request);
  std::vector<Image> eyes;
  nb::dict stats;
  double max_bound = 0.0, rms_bound = 0.0, render_ms = 0.0;
  std::uint64_t work = 0;
  std::string used;
  {
    nb::gil_scoped_release release;
    preflight_scene(scene, names, nullptr, {});
    VolumeSequence sequence(scene);
    const View view = view_of(scene);
    std::shared_ptr<const Volume> voxels = sequence.load(view.step);
    for (const EyeView& eye : eye_views(view)) {
      ConvergedReference result = render_converged_reference(*voxels, scene.transfer_function, eye.rays, view.width,
                                                             view.height, view.settings, {}, kind);
      max_bound = std::max(max_bound, result.max_bound);
      rms_bound = std::max(rms_bound, result.rms_bound);
      render_ms += result.render_ms;
      work += result.work;
      used = result.kind;
      eyes.push_back(std::move(result.image));
    }
  }
  stats["kind"] = used;
  stats["max_bound"] = max_bound;
  stats["rms_bound"] = rms_bound;
  stats["render_ms"] = render_ms;
  stats["work"] = work;
  nb::dict result;
  result["eyes"] = eye_arrays(eyes);
  result["stats"] = stats;
  result["background"] = background_of(scene);
  return result;
}

nb::dict compare(const AnyArray& a, const AnyArray& b) {
  const Image first = image_of(a, "a"), second = image_of(b, "b");
  if (first.width != second.width || first.height != second.height)
    throw InputError("compare: the images differ in size (" + std::to_string(first.width) + "x" +
                     std::to_string(first.height) + " and " + std::to_string(second.width) + "x" +
                     std::to_string(second.height) + ")");
  const ImageDifference d = image_difference(first, second);
  nb::dict result;
  result["max_abs"] = d.max_abs;
  result["rmse"] = d.rmse;
  result["psnr_db"] = d.psnr_db();
  result["non_finite"] = d.non_finite;
  return result;
}

glm::dvec4 background_vector(const std::tuple<double, double, double, double>& b) {
  return {std::get<0>(b), std::get<1>(b), std::get<2>(b), std::get<3>(b)};
}

nb::bytes png_bytes(const AnyArray& image, const std::tuple<double, double, double, double>& background) {
  const std::vector<std::uint8_t> file = png_file_bytes(image_of(image, "image"), background_vector(background));
  return nb::bytes(reinterpret_cast<const char*>(file.data()), file.size());
}

nb::object srgb8(const AnyArray& image, const std::tuple<double, double, double, double>& background) {
  const Image pixels = image_of(image, "image");
  auto bytes = std::make_unique<std::vector<std::uint8_t>>(srgb8_pixels(pixels, background_vector(background)));
  std::uint8_t* data = bytes->data();
  const std::size_t shape[3] = {std::size_t(pixels.height), std::size_t(pixels.width), 4};
  nb::capsule owner(bytes.release(), [](void* p) noexcept { delete static_cast<std::vector<std::uint8_t>*>(p); });
  return nb::cast(nb::ndarray<nb::numpy, std::uint8_t>(data, 3, shape, owner));
}

std::optional<VoxelType> voxel_type_named(const OptionalString& name) {
  if (!name) return std::nullopt;
  for (VoxelType type : all_voxel_types)
    if (to_string(type) == *name) return type;
  throw InputError("dtype=: '" + *name + "' is not a voxel type (uint8, int8, uint16, int16, float32)");
}

// A volume file read as `strata render` reads it (every reader of docs/formats.md): its voxels and
// what its header says.
nb::tuple read_volume(const std::string& path, std::optional<std::tuple<int, int, int>> dims, OptionalString dtype,
                      OptionalString variable, int time_step) {
  VolumeSource source;
  source.file = std::filesystem::absolute(path);
  if (dims) source.dims = {std::get<0>(*dims), std::get<1>(*dims), std::get<2>(*dims)};
  if (std::optional<VoxelType> type = voxel_type_named(dtype)) source.type = *type;
  if (variable) source.variable = *variable;
  source.time_step = time_step;
  Volume volume;
  {
    nb::gil_scoped_release release;
    volume = load_volume_file(source, glm::dvec3(1.0), false);
  }
  nb::dict info;
  info["dims"] = nb::make_tuple(volume.dims.x, volume.dims.y, volume.dims.z);
  info["type"] = to_string(volume.type);
  info["spacing"] = nb::make_tuple(volume.spacing.x, volume.spacing.y, volume.spacing.z);
  info["range"] = nb::make_tuple(volume.value_range.x, volume.value_range.y);
  info["file"] = volume.file;
  nb::list warnings;
  for (const std::string& warning : volume.warnings) warnings.append(warning);
  info["warnings"] = warnings;
  return nb::make_tuple(volume_array(std::move(volume)), info);
}

// An image `strata render` wrote: EXR as it is (linear premultiplied), PNG decoded to linear
// premultiplied float (up to its quantization).
nb::object read_image(const std::string& path) {
  const std::filesystem::path file(path);
  Image image = file.extension() == ".png" ? read_png(file) : read_exr(file).image;
  return image_array(std::move(image));
}

}  // namespace
}  // namespace strata::python

NB_MODULE(_strata, m) {
  using namespace strata;
  using namespace strata::python;
  m.doc() = "Strata's engine (the compiled half of the strata package)";
  // ValueError and RuntimeError subclasses, with the engine's one-line messages.
  nb::exception<InputError>(m, "InputError", PyExc_ValueError);
  nb::exception<vk::VulkanError>(m, "VulkanError", PyExc_RuntimeError);
  nb::exception<Cancelled>(m, "Cancelled", PyExc_RuntimeError);

  m.attr("VOXEL_TYPES") = kVoxelDtypes;
  m.def("version", [] { return std::string(strata::version()); });
  m.def("validation_enabled", [] { return shared_instance().validation(); });
  m.def("validation_messages", [] { return shared_instance().validation_messages(); });
  m.def("scene_file_text", &scene_file_text, "path"_a);

  nb::class_<SceneRenderer>(m, "SceneRenderer")
      .def(
          "__init__",
          [](SceneRenderer* self, const std::string& json, const std::string& origin, std::optional<AnyArray> volume,
             OptionalInt width, OptionalInt height, OptionalDouble step, OptionalDouble tolerance,
             OptionalString stereo, int devices, int bricks_per_device) {
            new (self) SceneRenderer(
                SceneRequest{json, origin, std::move(volume), overrides_of(width, height, step, tolerance), stereo},
                RendererLayout{devices, bricks_per_device});
          },
          "json"_a, "origin"_a, "volume"_a.none(), "width"_a.none(), "height"_a.none(), "step"_a.none(),
          "tolerance"_a.none(), "stereo"_a.none(), "devices"_a, "bricks_per_device"_a)
      .def(
          "render",
          [](SceneRenderer& self, const std::string& json, OptionalInt width, OptionalInt height, OptionalDouble step,
             OptionalDouble tolerance, OptionalString stereo) {
            return self.render(json, overrides_of(width, height, step, tolerance), stereo);
          },
          "json"_a, "width"_a.none(), "height"_a.none(), "step"_a.none(), "tolerance"_a.none(), "stereo"_a.none());

  m.def("reference", &reference, "json"_a, "origin"_a, "volume"_a.none(), "width"_a.none(), "height"_a.none(),
        "stereo"_a.none(), "kind"_a);
  m.def("compare", &compare, "a"_a, "b"_a);
  m.def("read_image", &read_image, "path"_a);
  m.def("png_bytes", &png_bytes, "image"_a, "background"_a);
  m.def("srgb8", &srgb8, "image"_a, "background"_a);
  m.def("read_volume", &read_volume, "path"_a, "dims"_a.none(), "dtype"_a.none(), "variable"_a.none(),
        "time_step"_a);
}
