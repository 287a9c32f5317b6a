#include "output_files.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include <strata/core/scene.hpp>

namespace strata::app {

namespace fs = std::filesystem;

namespace {

// Hidden, so that globs such as partials/*.exr never pick up a file still being written.
fs::path temporary_path(const fs::path& target) {
  std::string name = ".";  // appended, not "." + ...: GCC 12 warns falsely (-Wrestrict) on that form
  name += target.filename().string();
  name += '.';
  name += std::to_string(getpid());
  name += ".tmp";
  return target.parent_path() / name;
}

// The folder that exists and would hold `folder` once the missing part is made.
fs::path nearest_existing(fs::path folder) {
  std::error_code error;
  while (!fs::exists(folder, error)) {
    fs::path up = folder.parent_path();
    if (up.empty() || up == folder) return up.empty() ? fs::path(".") : up;
    folder = std::move(up);
  }
  return folder;
}

// Whether a new file can be made in `folder`: root passes permission checks, so only trying tells
// (a read-only mount, /proc, a full inode table).
int create_probe(const fs::path& folder) {
  const fs::path probe = folder / (".strata-probe-" + std::to_string(getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) return errno == EEXIST ? 0 : errno;
  ::close(fd);
  ::unlink(probe.c_str());
  return 0;
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); !from.empty() && at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

}  // namespace

void OutputSet::check_target(const std::string& flag, const fs::path& target) {
  const std::string name = flag + " " + target.string();
  if (!target.has_filename()) throw InputError(name + ": names a folder, not a file");
  std::error_code error;
  const fs::file_status status = fs::status(target, error);
  if (fs::is_directory(status)) throw InputError(name + ": is a folder");
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw InputError(name + ": not a regular file (outputs are written beside it and renamed over it)");
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path().lexically_normal();
  const fs::path existing = nearest_existing(folder);
  if (!fs::is_directory(existing, error)) throw InputError(name + ": " + existing.string() + " is not a folder");
  if (int why = create_probe(existing))
    throw InputError(name + ": cannot create files in " + existing.string() + ": " + std::strerror(why));
}

void OutputSet::create_folders(const fs::path& folder, const fs::path& target) {
  std::vector<fs::path> missing;
  std::error_code error;
  for (fs::path p = folder.lexically_normal(); !p.empty() && !fs::exists(p, error); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (fs::create_directory(*it, error)) created_folders_.push_back(*it);
    if (error) throw InputError(target.string() + ": cannot create folder " + it->string() + ": " + error.message());
  }
}

void OutputSet::write(const fs::path& target, const std::function<void(const fs::path&)>& write) {
  const fs::path key = fs::absolute(target).lexically_normal();
  std::size_t index = 0;
  while (index < entries_.size() && entries_[index].key != key) ++index;
  if (index == entries_.size()) {
    create_folders(target.parent_path(), target);
    entries_.push_back({target, temporary_path(target), key});  // before writing: a failure removes it
  }
  const Entry& entry = entries_[index];
  auto named = [&](const char* what) {
    std::string text = what;
    replace_all(text, entry.temporary.string(), target.string());
    return text;
  };
  try {
    write(entry.temporary);
  } catch (const std::system_error& e) {
    throw InputError(target.string() + ": " + e.code().message());
  } catch (const InputError& e) {
    throw InputError(named(e.what()));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(named(e.what()));
  } catch (const std::exception& e) {
    throw std::runtime_error(named(e.what()));
  }
}

void OutputSet::commit() {
  for (; renamed_ < entries_.size(); ++renamed_) {
    const Entry& entry = entries_[renamed_];
    std::error_code error;
    fs::rename(entry.temporary, entry.target, error);
    if (error) {
      const std::string message = entry.target.string() + ": " + error.message();
      discard();
      throw InputError(message);
    }
  }
  finished_ = true;
}

std::vector<fs::path> OutputSet::targets() const {
  std::vector<fs::path> targets;
  for (const Entry& entry : entries_) targets.push_back(entry.target);
  return targets;
}

OutputSet::~OutputSet() { discard(); }

void OutputSet::discard() noexcept {
  if (finished_) return;
  finished_ = true;
  std::error_code error;
  for (std::size_t i = 0; i < entries_.size(); ++i) fs::remove(i < renamed_ ? entries_[i].target : entries_[i].temporary, error);
  // Innermost first; a folder something else has put files into since stays.
  for (auto it = created_folders_.rbegin(); it != created_folders_.rend(); ++it) fs::remove(*it, error);
}

void write_output_file(const fs::path& target, const std::function<void(const fs::path&)>& write) {
  OutputSet set;
  set.write(target, write);
  set.commit();
}

}  // namespace strata::app
