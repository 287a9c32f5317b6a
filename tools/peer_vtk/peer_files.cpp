// strata_peer_files: the files that let VTK render a Strata scene, and the error of its image.
//
//   strata_peer_files export SCENE.json DIR   DIR/volume.raw and DIR/peer_scene.json for vtk_render.py
//   strata_peer_files to-exr VTK.raw WIDTH HEIGHT OUT.exr   VTK's RGBA8 framebuffer as an EXR
//
// VTK samples its image data at points, Strata at cell centres with clamp to edge. The exported volume
// is the scene's padded by one replicated voxel on each side, its points placed at Strata's cell
// centres: VTK's trilinear interpolation, cropped to Strata's box, then matches Strata's everywhere,
// including the outer half voxel where Strata clamps.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <strata/io/image_files.hpp>
#include <strata/core/scene.hpp>
#include <strata/io/scene_file.hpp>

namespace strata {
namespace {

void export_scene(const std::filesystem::path& scene_path, const std::filesystem::path& dir) {
  Scene scene = load_scene_file(scene_path);
  Volume volume = make_volume(scene);
  if (volume.type != VoxelType::uint8) throw InputError(scene_path.string() + ": the VTK comparison takes uint8 volumes only");
  if (scene.camera.projection != Projection::perspective)
    throw InputError(scene_path.string() + ": the VTK comparison takes perspective cameras only");
  const glm::ivec3 d = volume.dims, padded = d + 2;
  std::vector<unsigned char> voxels(std::size_t(padded.x) * std::size_t(padded.y) * std::size_t(padded.z));
  auto inside = [](int i, int n) { return std::size_t(std::clamp(i - 1, 0, n - 1)); };
  std::size_t out = 0;
  for (int z = 0; z < padded.z; ++z)
    for (int y = 0; y < padded.y; ++y)
      for (int x = 0; x < padded.x; ++x)
        voxels[out++] = static_cast<unsigned char>(volume.data[volume.index(inside(x, d.x), inside(y, d.y), inside(z, d.z))]);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "volume.raw", std::ios::binary).write(reinterpret_cast<const char*>(voxels.data()),
                                                            std::streamsize(voxels.size()));
  nlohmann::json points = nlohmann::json::array();
  for (const ControlPoint& p : scene.transfer_function.points())
    points.push_back({p.value, p.color.r, p.color.g, p.color.b, p.sigma});
  const glm::dvec3 lo = volume.box_lo(), hi = volume.box_hi(), s = volume.spacing;
  nlohmann::json peer = {
      {"volume", "volume.raw"},
      {"padded_dims", {padded.x, padded.y, padded.z}},
      {"spacing", {s.x, s.y, s.z}},
      {"origin", {lo.x - 0.5 * s.x, lo.y - 0.5 * s.y, lo.z - 0.5 * s.z}},  // padded voxel 0's centre
      {"box", {lo.x, hi.x, lo.y, hi.y, lo.z, hi.z}},
      {"transfer_function", points},
      {"eye", {scene.camera.eye.x, scene.camera.eye.y, scene.camera.eye.z}},
      {"target", {scene.camera.target.x, scene.camera.target.y, scene.camera.target.z}},
      {"up", {scene.camera.up.x, scene.camera.up.y, scene.camera.up.z}},
      {"fov_y_deg", scene.camera.fov_y_deg},
      {"width", scene.width},
      {"height", scene.height},
      {"step", scene.render.step}};
  std::ofstream(dir / "peer_scene.json") << peer.dump(1) << "\n";
  std::cout << "wrote " << (dir / "volume.raw").string() << " and " << (dir / "peer_scene.json").string() << "\n";
}

// VTK's framebuffer is linear 8-bit RGBA over a transparent black background, which is premultiplied
// (vtkImageWriter stores the top row first). As an EXR, `strata compare` measures it like any render.
void framebuffer_to_exr(const std::filesystem::path& raw_path, int width, int height, const std::filesystem::path& out) {
  Image image(width, height);
  std::vector<unsigned char> bytes(image.pixels.size() * 4);
  std::ifstream file(raw_path, std::ios::binary);
  if (!file.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())) || file.peek() != EOF)
    throw InputError(raw_path.string() + ": not " + std::to_string(width) + " x " + std::to_string(height) +
                     " RGBA8 pixels");
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    image.pixels[i] = glm::vec4(bytes[4 * i], bytes[4 * i + 1], bytes[4 * i + 2], bytes[4 * i + 3]) / 255.0f;
  write_exr(image, out, {{"strata_source", "VTK framebuffer " + raw_path.string()}});
}

}  // namespace
}  // namespace strata

int main(int argc, char** argv) {
  try {
    std::string command = argc > 1 ? argv[1] : "";
    if (argc == 4 && command == "export") strata::export_scene(argv[2], argv[3]);
    else if (argc == 6 && command == "to-exr") strata::framebuffer_to_exr(argv[2], std::stoi(argv[3]), std::stoi(argv[4]), argv[5]);
    else {
      std::cerr << "usage: strata_peer_files export SCENE.json DIR | to-exr VTK.raw WIDTH HEIGHT OUT.exr\n";
      return 2;
    }
  } catch (const std::exception& e) {
    std::cerr << "strata_peer_files: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
