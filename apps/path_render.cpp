#include "path_render.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>

#include <strata/core/camera_path.hpp>
#include <strata/core/number_text.hpp>
#include <strata/io/camera_path_file.hpp>
#include <strata/io/volume_sequence.hpp>
#include <strata/render/preflight.hpp>
#include <strata/render/renderer.hpp>
#include <strata/render/views.hpp>
#include "commands.hpp"
#include "frame_plan.hpp"
#include "render_report.hpp"
#include "view_outputs.hpp"

namespace strata::app {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The movie's length: --frames as a count, the same range as without --path. "all" plays a
// time-varying volume's steps, which says nothing about how long a path should take.
int movie_frames(const PathRenderRequest& request) {
  if (!request.frames_given) throw InputError("--path: needs --frames N, the number of frames along the path");
  if (request.frames == "all")
    throw InputError("--frames all: plays the time steps once; with --path give the movie's frame count");
  try {
    return int(plan_frames(request.frames, 1, {}).steps.size());  // the same count, checked the same way
  } catch (const InputError&) {
    throw InputError("--frames: expected a count in [1, 100000] with --path, got \"" + request.frames + "\"");
  }
}

// Every --out names one file a frame: a movie of several frames needs a frame pattern in each.
void check_movie_outputs(const PathRenderRequest& request, int frames, StereoMode mode) {
  check_output_paths(request.outputs, mode);
  if (frames == 1) return;
  for (const std::string& out : request.outputs)
    if (!is_frame_pattern(out))
      throw InputError("--out " + out + ": a path of " + std::to_string(frames) +
                       " frames writes one file a frame; name them with a pattern such as movie/%04d.png");
}

StereoMode movie_stereo_mode(const PathRenderRequest& request, const CameraPath& path) {
  if (request.stereo) return *request.stereo;
  if (std::optional<StereoMode> mode = path_stereo_mode(path)) return *mode;
  throw InputError(request.path_file + ": keyframes: not all in one stereo mode; a movie has one (--stereo " +
                   "sets it)");
}

// Every frame's camera and stereo settings, the flags over the path's.
std::vector<Keyframe> movie_keyframes(const PathRenderRequest& request, const CameraPath& path, int frames,
                                      StereoMode mode) {
  std::vector<Keyframe> keys = path_frames(path, frames);
  for (Keyframe& key : keys) {
    key.stereo.mode = mode;
    if (request.eye_separation) key.stereo.eye_separation = request.eye_separation;
    if (request.convergence) key.stereo.convergence = request.convergence;
  }
  return keys;
}

// How the checks name a frame's camera: by its keyframe where it is one, else by frame number.
SettingNames frame_names(const PathRenderRequest& request, const CameraPath& path, int frame, int frames) {
  const double u = frame_parameter(frame, frames, int(path.keyframes.size()));
  const std::string where = u == std::floor(u)
                                ? request.path_file + ": keyframes[" + std::to_string(int(u)) + "]."
                                : request.path_file + ": frame " + std::to_string(frame) + " (between keyframes " +
                                      std::to_string(int(u)) + " and " + std::to_string(int(u) + 1) + "): ";
  SettingNames names = request.names;
  for (const char* key : {"camera", "camera.eye", "camera.target", "camera.up", "camera.fov_y_deg", "camera.height"})
    names.set_by_flag(key, where + key);
  if (!request.eye_separation) names.set_by_flag("stereo.eye_separation", where + "stereo.eye_separation");
  if (!request.convergence) names.set_by_flag("stereo.convergence", where + "stereo.convergence");
  return names;
}

Scene frame_scene(Scene scene, const Keyframe& key) {
  scene.camera = key.camera;
  scene.stereo = key.stereo;
  return scene;
}

// Parallax needs an eye point: a stereo movie needs a perspective path.
void check_stereo(const PathRenderRequest& request, const CameraPath& path, StereoMode mode) {
  if (mode != StereoMode::mono && path.keyframes.front().camera.projection != Projection::perspective)
    throw InputError((request.stereo ? std::string("--stereo") : request.path_file + ": keyframes[0].stereo.mode") +
                     ": stereo needs a perspective camera");
}

// Every frame's view against the ray caster's limits, before the first renders: a path that
// zooms out of reach fails in milliseconds, not at frame 900. A message about another setting (the
// step too small for a frame's view) says which frame.
void check_frames(const PathRenderRequest& request, const CameraPath& path, const Scene& scene,
                  const DeclaredVolume& volume, const std::vector<Keyframe>& keys) {
  const int frames = int(keys.size());
  for (int i = 0; i < frames; ++i) {
    try {
      check_scene_numbers(frame_scene(scene, keys[std::size_t(i)]), volume, frame_names(request, path, i, frames));
    } catch (const InputError& e) {
      const std::string message = e.what();
      if (message.starts_with(request.path_file + ": ")) throw;
      throw InputError(message + " (at frame " + std::to_string(i) + " of " + request.path_file + ")");
    }
  }
}

// "[#####...............] 41 ms, about 12 s left": a bar of the frames done, the last frame's time,
// and the time left at the mean rate so far (start-up included: it is paid once).
std::string progress_detail(double frame_ms, double elapsed_ms, int done, int frames) {
  constexpr int kBar = 20;
  const int filled = int(std::int64_t(done) * kBar / frames);
  const double seconds = elapsed_ms / done * (frames - done) / 1000.0;
  return "[" + std::string(std::size_t(filled), '#') + std::string(std::size_t(kBar - filled), '.') + "] " +
         std::to_string(int(frame_ms)) + " ms, about " + std::to_string(std::lround(seconds)) + " s left";
}

// `strata render`'s summary line and start-up, then the files.
void print_summary(const RenderReport& report, const std::vector<std::string>& written) {
  std::cout << "path: " << summary_line(report) << "\n";
  std::cout << "start-up (upload, pipeline): " << int(report.startup_ms) << " ms\n";
  if (written.size() > 4)
    std::cout << "wrote " << written.size() << " files, " << written.front() << " .. " << written.back() << "\n";
  else
    for (const std::string& out : written) std::cout << "wrote " << out << "\n";
}

// Every frame in order on the one renderer, each written into `outputs` as it is done and recorded
// in `report`; returns the files written (renamed into place at commit). The progress line is
// finished before the caller prints.
std::vector<std::string> render_movie(const PathRenderRequest& request, const std::vector<Keyframe>& keys,
                                      const Scene& scene, StereoMode mode, Renderer& renderer, OutputSet& outputs,
                                      RenderReport& report) {
  const int frames = int(keys.size());
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> written;
  Frame frame;
  Progress progress("path frame", frames, request.quiet);
  for (int i = 0; i < frames; ++i) {
    View view = view_of(frame_scene(scene, keys[std::size_t(i)]));
    view.step = i % renderer.steps();
    renderer.render(view, frame);
    const FrameStats& stats = frame.stats;
    report.frames.push_back({stats.render_ms, stats.readback_ms, stats.composite_ms, stats.samples,
                             stats.upload_wait_ms, double(stats.uploaded_bytes), view.step});
    for (const std::string& event : stats.events) {
      report.events.push_back(event);
      if (!request.quiet) std::cerr << "strata: " << event << "\n";
    }
    RenderedViews shown;  // the frame's images, lent and taken back: the next frame reuses their pages
    shown.eyes.swap(frame.eyes);
    for (const std::string& out :
         write_views(outputs, shown, mode, scene.render.background, frame_outputs(request.outputs, i)))
      written.push_back(out);
    shown.eyes.swap(frame.eyes);
    progress.update(i + 1, progress_detail(report.frames.back().frame_ms(), ms_since(start), i + 1, frames));
  }
  return written;
}

}  // namespace

int run_path_render(const PathRenderRequest& request) {
  const CameraPath path = load_camera_path(request.path_file);
  const int frames = movie_frames(request);
  const StereoMode mode = movie_stereo_mode(request, path);
  check_movie_outputs(request, frames, mode);
  if (!request.stats.empty()) OutputSet::check_target("--stats", request.stats);
  check_stereo(request, path, mode);
  const Scene scene = request.prepare_scene();
  vk::Instance instance;
  const std::vector<Keyframe> keys = movie_keyframes(request, path, frames, mode);
  const DeclaredVolume declared = preflight_scene(frame_scene(scene, keys.front()),
                                                  frame_names(request, path, 0, frames), &instance,
                                                  multi_device_options(request.sort_last));
  check_frames(request, path, scene, declared, keys);

  const auto start = std::chrono::steady_clock::now();
  VolumeSequence sequence(scene);
  RendererOptions options = renderer_options(request.sort_last);
  options.settings = scene.render;
  Renderer renderer(instance, sequence, scene.transfer_function, options);
  RenderReport report;
  report.width = scene.width;
  report.height = scene.height;
  report.startup_ms = ms_since(start);
  describe_renderer(renderer.devices(), scene, request.sort_last, report);
  OutputSet outputs;
  const std::vector<std::string> written = render_movie(request, keys, scene, mode, renderer, outputs, report);
  report.dispatches = renderer.devices().dispatches();
  report.uploads = renderer.devices().uploads();
  report.devices_lost = renderer.devices().devices_lost();
  report.ert_error_bound = renderer.ert_error_bound(scene.render);
  if (!request.stats.empty()) write_stats_json(outputs, report, request.stats);
  outputs.commit();
  if (!request.quiet) print_summary(report, written);
  return validation_exit_code(instance);
}

}  // namespace strata::app
