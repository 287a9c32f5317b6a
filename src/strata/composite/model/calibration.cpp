#include "strata/composite/model/calibration.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "strata/composite/run_length_codec.hpp"

namespace strata::model {
namespace {

template <class Work>
double median_seconds(int repetitions, Work&& work) {
  work();  // warms the caches and the buffers' pages, as a second frame finds them
  std::vector<double> s;
  for (int i = 0; i < repetitions; ++i) {
    const auto start = std::chrono::steady_clock::now();
    work();
    s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  return s[s.size() / 2];
}

// Every pixel active (alpha in (0, 1)): the messages carry each one.
PartialImage active_layer(int size) {
  PartialImage p{0, Rect{0, 0, size, size}, std::vector<glm::vec4>(std::size_t(size) * std::size_t(size))};
  for (std::size_t i = 0; i < p.pixels.size(); ++i) {
    const float a = 0.2f + 0.5f * float(i % 97) / 97.0f;
    p.pixels[i] = {0.3f * a, 0.5f * a, 0.7f * a, a};
  }
  return p;
}

const TimedOperation& find(const std::vector<TimedOperation>& operations, const std::string& name) {
  for (const TimedOperation& o : operations)
    if (o.name == name && o.pixels > 0.0) return o;
  throw std::invalid_argument("calibration: no timed '" + name + "' operation");
}

}  // namespace

std::vector<TimedOperation> time_operations(int size, int repetitions) {
  if (size < 16) throw std::invalid_argument("calibration: the layer must be at least 16x16");
  const PartialImage layer = active_layer(size);
  const PartialImage empty{0, layer.rect, std::vector<glm::vec4>(layer.pixels.size(), glm::vec4(0.0f))};
  const Rect whole = layer.rect;
  const double pixels = double(whole.area());
  std::vector<std::byte> message, scratch;
  encode_runs(layer, whole, message);
  PartialImage acc{-1, whole, std::vector<glm::vec4>(layer.pixels.size(), glm::vec4(0.0f))};
  Image image(size, size);
  std::vector<TimedOperation> ops;
  ops.push_back({"scan", pixels, median_seconds(repetitions, [&] { encode_runs(empty, whole, scratch); })});
  ops.push_back({"encode", pixels, median_seconds(repetitions, [&] { encode_runs(layer, whole, scratch); })});
  ops.push_back({"decode", pixels, median_seconds(repetitions, [&] { RunView view(message); (void)view; })});
  const RunView view(message);
  // acc stays partly transparent through the repetitions (alpha < 1), so over() does full work.
  ops.push_back({"blend runs", pixels, median_seconds(repetitions, [&] { blend_behind(acc, view); })});
  ops.push_back({"blend dense", pixels, median_seconds(repetitions, [&] { blend_behind(acc, layer, whole); })});
  ops.push_back({"paste", pixels, median_seconds(repetitions, [&] { paste_covering(image, view); })});
  return ops;
}

PixelCosts fit_pixel_costs(const std::vector<TimedOperation>& ops) {
  auto per_pixel = [&](const char* name) { return find(ops, name).seconds / find(ops, name).pixels; };
  PixelCosts c;
  c.encode_scan = per_pixel("scan");
  c.encode_active = std::max(0.0, per_pixel("encode") - c.encode_scan);
  c.decode_active = per_pixel("decode");
  c.blend_active = per_pixel("blend runs");
  c.blend_dense = per_pixel("blend dense");
  c.copy = per_pixel("paste");
  return c;
}

double predicted_seconds(const PixelCosts& c, const TimedOperation& o) {
  double per_pixel = 0.0;
  if (o.name == "scan") per_pixel = c.encode_scan;
  else if (o.name == "encode") per_pixel = c.encode_scan + c.encode_active;
  else if (o.name == "decode") per_pixel = c.decode_active;
  else if (o.name == "blend runs") per_pixel = c.blend_active;
  else if (o.name == "blend dense") per_pixel = c.blend_dense;
  else if (o.name == "paste") per_pixel = c.copy;
  else throw std::invalid_argument("calibration: unknown operation '" + o.name + "'");
  return per_pixel * o.pixels;
}

}  // namespace strata::model
