#include "strata/io/strict_json.hpp"

#include <set>
#include <vector>

#include "strata/core/errors.hpp"

namespace strata {

namespace {

using nlohmann::json;

// Where the parser is: one frame per open object or array, so that a duplicate key can be named by
// its path and each object's keys are compared only with that object's.
class KeyTracker {
 public:
  explicit KeyTracker(std::string name) : name_(std::move(name)) {}

  bool on_event(json::parse_event_t event, const json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: frames_.push_back({true, child_path()}); break;
      case json::parse_event_t::array_start: frames_.push_back({false, child_path()}); break;
      case json::parse_event_t::key: add_key(parsed.get<std::string>()); break;
      case json::parse_event_t::value: count_child(); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        count_child();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::string path;
    std::set<std::string> keys{};
    std::string key{};
    std::size_t children = 0;
  };

  std::string child_path() const {
    if (frames_.empty()) return "";
    const Frame& f = frames_.back();
    if (!f.object) return f.path + "[" + std::to_string(f.children) + "]";
    return f.path.empty() ? f.key : f.path + "." + f.key;
  }
  void add_key(const std::string& key) {
    Frame& f = frames_.back();
    f.key = key;
    if (!f.keys.insert(key).second) throw InputError(name_ + ": " + child_path() + ": appears twice in one object");
  }
  void count_child() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().children;
  }

  std::string name_;
  std::vector<Frame> frames_;
};

}  // namespace

json parse_strict_json(const std::string& text, const std::string& name) {
  // JSON text holds no raw NUL anywhere (inside strings it must be escaped), and the parser would take
  // one for the end of the input.
  if (std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw InputError(name + ": invalid JSON: a NUL byte at byte " + std::to_string(nul));
  KeyTracker tracker(name);
  try {
    return json::parse(text, [&](int, json::parse_event_t event, json& parsed) { return tracker.on_event(event, parsed); });
  } catch (const json::exception& e) {  // parse_error, and out_of_range for e.g. 1e400
    throw InputError(name + ": invalid JSON: " + e.what());
  }
}

}  // namespace strata
