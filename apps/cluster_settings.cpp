#include "cluster_settings.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace strata::app {
namespace {

std::string number_text(double value, const char* format) {
  char text[40];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

std::string list_text(std::span<const double> values, const char* format) {
  if (values.size() == 1) return number_text(values[0], format);
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + number_text(values[i], format);
  return text + "]";
}

std::string generator_name(const VolumeSource& source) {
  if (!source.generator) return source.files.empty() ? "file" : "files";
  switch (*source.generator) {
    case Generator::marschner_lobb: return "marschner-lobb";
    case Generator::constant: return "constant";
    case Generator::sphere: return "sphere";
    case Generator::blobs: return "blobs";
  }
  return "?";
}

void put_string(std::vector<std::byte>& out, const std::string& text) {
  const std::uint32_t size = std::uint32_t(text.size());
  const auto* p = reinterpret_cast<const std::byte*>(&size);
  out.insert(out.end(), p, p + sizeof(size));
  const auto* q = reinterpret_cast<const std::byte*>(text.data());
  out.insert(out.end(), q, q + text.size());
}

std::string get_string(std::span<const std::byte> message, std::size_t& at) {
  std::uint32_t size = 0;
  if (message.size() - at < sizeof(size)) throw std::runtime_error("settings: a truncated message");
  std::memcpy(&size, message.data() + at, sizeof(size));
  at += sizeof(size);
  if (message.size() - at < size) throw std::runtime_error("settings: a truncated message");
  std::string text(reinterpret_cast<const char*>(message.data() + at), size);
  at += size;
  return text;
}

}  // namespace

void Settings::add(const std::string& key, std::span<const double> values) {
  entries_.push_back({key, list_text(values, "%.17g"), list_text(values, "%g")});
}
void Settings::add(const std::string& key, double value) { add(key, std::span(&value, 1)); }
void Settings::add(const std::string& key, int value) { add(key, std::to_string(value)); }
void Settings::add(const std::string& key, bool value) { add(key, value ? "true" : "false"); }
void Settings::add(const std::string& key, const std::string& value) { entries_.push_back({key, value, value}); }
void Settings::add(const std::string& key, glm::dvec2 v) { add(key, std::vector<double>{v.x, v.y}); }
void Settings::add(const std::string& key, glm::dvec3 v) { add(key, std::vector<double>{v.x, v.y, v.z}); }
void Settings::add(const std::string& key, glm::dvec4 v) { add(key, std::vector<double>{v.x, v.y, v.z, v.w}); }
void Settings::add(const std::string& key, glm::ivec3 v) {
  std::string text = "[";
  for (int i = 0; i < 3; ++i) text.append(i ? ", " : "").append(std::to_string(v[i]));
  add(key, text + "]");
}

std::vector<std::byte> Settings::encode() const {
  std::vector<std::byte> out;
  for (const Entry& e : entries_) {
    put_string(out, e.key);
    put_string(out, e.exact);
    put_string(out, e.shown);
  }
  return out;
}

Settings Settings::decode(std::span<const std::byte> message) {
  Settings settings;
  for (std::size_t at = 0; at < message.size();) {
    Entry e;
    e.key = get_string(message, at);
    e.exact = get_string(message, at);
    e.shown = get_string(message, at);
    settings.entries_.push_back(std::move(e));
  }
  return settings;
}

std::optional<std::string> Settings::difference_from(const Settings& rank0) const {
  for (std::size_t i = 0; i < std::max(entries_.size(), rank0.entries_.size()); ++i) {
    if (i >= entries_.size() || i >= rank0.entries_.size() || entries_[i].key != rank0.entries_[i].key)
      return "the settings differ from rank 0's after " + (i > 0 ? entries_[i - 1].key : std::string("the start"));
    const Entry &mine = entries_[i], &theirs = rank0.entries_[i];
    if (mine.exact == theirs.exact) continue;
    // Values that differ beyond %g are shown in full.
    const bool shown_apart = mine.shown != theirs.shown;
    return mine.key + " is " + (shown_apart ? mine.shown : mine.exact) + " here but " +
           (shown_apart ? theirs.shown : theirs.exact) + " on rank 0 (every rank must render the same scene " +
           "with the same flags)";
  }
  return std::nullopt;
}

Settings scene_settings(const Scene& scene) {
  Settings s;
  const VolumeSource& v = scene.volume;
  s.add("volume.generator", generator_name(v));
  s.add("volume.dims", v.dims);
  s.add("volume.type", to_string(v.type));
  if (v.range) s.add("volume.range", *v.range);
  else s.add("volume.range", "none");
  s.add("volume.value", v.value);
  s.add("volume.value_inside", v.value_inside);
  s.add("volume.value_outside", v.value_outside);
  s.add("volume.radius", v.radius);
  s.add("volume.time_steps", v.files.empty() ? glm::dvec2(v.steps, 0) : glm::dvec2(v.file_steps));
  s.add("volume.time_step", v.time_step_given ? std::to_string(v.time_step) : "every step");
  s.add("volume.variable", v.variable);
  s.add("spacing", scene.spacing);
  s.add("spacing given", scene.spacing_from_scene);
  const std::vector<ControlPoint>& points = scene.transfer_function.points();
  s.add("transfer_function.points count", int(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ControlPoint& p = points[i];
    const double point[] = {p.value, p.color.r, p.color.g, p.color.b, p.sigma};
    s.add("transfer_function.points[" + std::to_string(i) + "]", std::span<const double>(point));
  }
  const Camera& c = scene.camera;
  s.add("camera.projection", c.projection == Projection::perspective ? "perspective" : "orthographic");
  s.add("camera.eye", c.eye);
  s.add("camera.target", c.target);
  s.add("camera.up", c.up);
  s.add("camera.fov_y_deg", c.fov_y_deg);
  s.add("camera.height", c.ortho_height);
  s.add("image.width", scene.width);
  s.add("image.height", scene.height);
  const RenderSettings& r = scene.render;
  s.add("render.step", r.step);
  s.add("render.ert_transmittance", r.ert_transmittance);
  s.add("render.background", r.background);
  s.add("render.skipping", r.skipping);
  s.add("render.shading", r.shading);
  s.add("render.preintegration", r.preintegration);
  s.add("render.filter", r.filter == Filter::cubic ? "cubic" : "linear");
  if (r.clip.crop) {
    const double crop[] = {r.clip.crop->lo.x, r.clip.crop->lo.y, r.clip.crop->lo.z,
                           r.clip.crop->hi.x, r.clip.crop->hi.y, r.clip.crop->hi.z};
    s.add("render.crop", std::span<const double>(crop));
  } else {
    s.add("render.crop", "none");
  }
  s.add("render.clip count", int(r.clip.planes.size()));
  for (std::size_t i = 0; i < r.clip.planes.size(); ++i) {
    const ClipPlane& p = r.clip.planes[i];
    const double plane[] = {p.normal.x, p.normal.y, p.normal.z, p.offset};
    s.add("render.clip[" + std::to_string(i) + "]", std::span<const double>(plane));
  }
  s.add("lighting.ambient", r.lighting.ambient);
  s.add("lighting.diffuse", r.lighting.diffuse);
  s.add("lighting.specular", r.lighting.specular);
  s.add("lighting.shininess", r.lighting.shininess);
  s.add("stereo.mode", to_string(scene.stereo.mode));
  for (auto [key, value] : {std::pair{"stereo.eye_separation", scene.stereo.eye_separation},
                             std::pair{"stereo.convergence", scene.stereo.convergence}})
    if (value) s.add(key, *value);
    else s.add(key, "default");
  return s;
}

void add_volume_settings(Settings& settings, const Volume& description) {
  settings.add("volume dims", description.dims);
  settings.add("volume voxel type", to_string(description.type));
  settings.add("volume spacing", description.spacing);
}

void agree_on_settings(RankAgreement& agreement, const Settings& mine) {
  const Settings rank0 = Settings::decode(agreement.communicator().broadcast(mine.encode()));
  agreement.step([&] {
    if (std::optional<std::string> difference = mine.difference_from(rank0)) throw InputError(*difference);
  });
}

}  // namespace strata::app
