#pragma once
// What every rank of a cluster render must share, setting by setting: the prepared scene, the flags
// that change the partition, the exchange or the frames, and the volume's description. Ranks that
// disagree would composite a mixed image (or wait for messages of another pattern), so start-up
// compares each rank's settings with rank 0's and names the first that differs (docs/cluster.md).
// Volume file paths are not settings: nodes may mount the same file under different names.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "cluster_agreement.hpp"
#include <strata/core/scene.hpp>

namespace strata::app {

class Settings {
 public:
  // Numbers compare exactly and are shown as %g.
  void add(const std::string& key, double value);
  void add(const std::string& key, int value);
  void add(const std::string& key, bool value);
  void add(const std::string& key, const std::string& value);
  void add(const std::string& key, const char* value) { add(key, std::string(value)); }
  void add(const std::string& key, glm::dvec2 value);
  void add(const std::string& key, glm::dvec3 value);
  void add(const std::string& key, glm::dvec4 value);
  void add(const std::string& key, glm::ivec3 value);
  void add(const std::string& key, std::span<const double> values);  // a list, shown as [a, b, ...]

  std::vector<std::byte> encode() const;
  static Settings decode(std::span<const std::byte> message);  // throws std::runtime_error if malformed
  // The first setting in which this rank differs from rank 0's, in words ("render.step is 0.02 here
  // but 0.01 on rank 0"); nullopt when they agree.
  std::optional<std::string> difference_from(const Settings& rank0) const;

 private:
  struct Entry {
    std::string key, exact, shown;
  };
  std::vector<Entry> entries_;
};

// The scene as rendered (after the flags that override it): every key that can change the image.
Settings scene_settings(const Scene& scene);
// The volume's shape: dims, voxel type and spacing (the voxels themselves are not compared).
void add_volume_settings(Settings& settings, const Volume& description);

// A step: rank 0's settings go to every rank, and a rank whose settings differ fails it with an
// InputError naming the setting. Called by every rank.
void agree_on_settings(RankAgreement& agreement, const Settings& mine);

}  // namespace strata::app
