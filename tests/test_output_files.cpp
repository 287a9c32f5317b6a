// Checked writes and the output set: a write to a full disk is an error with the OS's reason (never a
// silent short file), and a run's files appear together at commit or not at all, their folders too.
// /dev/full (every write fails with ENOSPC) stands in for a full disk; tests/output_files_tests.sh runs
// the command on a file size limit and a small tmpfs.
#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <system_error>

#include <strata/io/checked_file.hpp>
#include <strata/io/image_files.hpp>
#include "output_files.hpp"
#include <strata/core/scene.hpp>
#include <strata/io/stereo_images.hpp>
#include "temp_dir.hpp"

namespace strata {
namespace {

namespace fs = std::filesystem;
using app::OutputSet;
using testing::TempDir;

const fs::path kFullDisk = "/dev/full";

Image small_image() {
  Image image(8, 8);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = glm::vec4(0.25f, 0.5f, 0.75f, 1.0f);
  return image;
}

// Expects `call` to throw std::system_error with `code`, its message naming `path`.
void expect_system_error(int code, const fs::path& path, const std::function<void()>& call) {
  try {
    call();
    ADD_FAILURE() << "no error writing " << path;
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), code) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(path.string() + ": ", 0), 0u) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a std::system_error: " << e.what();
  }
}

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(CheckedWrites, ExrToAFullDiskFailsWithNoSpace) {
  expect_system_error(ENOSPC, kFullDisk, [] { write_exr(small_image(), kFullDisk); });
}

TEST(CheckedWrites, PngToAFullDiskFailsWithNoSpace) {
  expect_system_error(ENOSPC, kFullDisk, [] { write_png(small_image(), glm::dvec4(0.0), kFullDisk); });
}

TEST(CheckedWrites, MultiviewExrToAFullDiskFailsWithNoSpace) {
  expect_system_error(ENOSPC, kFullDisk, [] { write_multiview_exr(small_image(), small_image(), kFullDisk); });
}

TEST(CheckedWrites, TextToAFullDiskFailsWithNoSpace) {
  // A few bytes stay in the buffer until the close: the close must be checked too.
  expect_system_error(ENOSPC, kFullDisk, [] { write_file(kFullDisk, "{}\n"); });
}

TEST(CheckedWrites, AFileThatCannotBeOpenedNamesItsReason) {
  TempDir dir;
  expect_system_error(ENOENT, dir / "no_such_folder" / "a.exr", [&] { write_exr(small_image(), dir / "no_such_folder" / "a.exr"); });
}

TEST(OutputSet, NothingAppearsBeforeCommitAndEverythingAfter) {
  TempDir dir;
  OutputSet set;
  set.write(dir / "a.txt", [](const fs::path& file) { write_file(file, "a"); });
  set.write(dir / "sub" / "b.exr", [](const fs::path& file) { write_exr(small_image(), file); });
  EXPECT_FALSE(fs::exists(dir / "a.txt"));
  EXPECT_FALSE(fs::exists(dir / "sub" / "b.exr"));
  set.commit();
  EXPECT_EQ(read_text(dir / "a.txt"), "a");
  EXPECT_EQ(read_exr(dir / "sub" / "b.exr").image.pixels, small_image().pixels);
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir.path())) files += entry.is_regular_file();
  EXPECT_EQ(files, 2) << "temporary files left";
}

TEST(OutputSet, AnUncommittedSetRemovesItsFilesAndTheFoldersItMade) {
  TempDir dir;
  fs::create_directories(dir / "kept");
  write_text(dir / "kept" / "old.txt", "old");
  {
    OutputSet set;
    set.write(dir / "new" / "deeper" / "a.txt", [](const fs::path& file) { write_file(file, "a"); });
    set.write(dir / "kept" / "old.txt", [](const fs::path& file) { write_file(file, "new"); });
    set.write(dir / "kept" / "b.txt", [](const fs::path& file) { write_file(file, "b"); });
  }
  EXPECT_FALSE(fs::exists(dir / "new"));
  EXPECT_EQ(read_text(dir / "kept" / "old.txt"), "old");  // a file the run would have replaced is untouched
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "kept"), fs::directory_iterator()), 1);
}

TEST(OutputSet, AFailedWriteNamesTheTargetAndTheOsReason) {
  TempDir dir;
  OutputSet set;
  try {
    set.write(dir / "a.exr", [](const fs::path& file) {
      throw std::system_error(ENOSPC, std::generic_category(), file.string());
    });
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "a.exr").string() + ": No space left on device");
  }
}

TEST(OutputSet, OtherErrorsNameTheTargetNotTheTemporaryFile) {
  TempDir dir;
  OutputSet set;
  try {
    set.write(dir / "a.exr", [](const fs::path& file) { throw std::invalid_argument(file.string() + ": empty image"); });
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "a.exr").string() + ": empty image");
  }
}

TEST(OutputSet, ATargetWrittenAgainIsOneFileWithTheLastContents) {
  TempDir dir;
  OutputSet set;
  set.write(dir / "a.txt", [](const fs::path& file) { write_file(file, "first"); });
  set.write(dir / "." / "a.txt", [](const fs::path& file) { write_file(file, "second"); });
  ASSERT_EQ(set.targets().size(), 1u);
  set.commit();
  EXPECT_EQ(read_text(dir / "a.txt"), "second");
}

TEST(OutputSet, AFailedRenameRemovesTheTargetsAlreadyRenamed) {
  TempDir dir;
  OutputSet set;
  set.write(dir / "a.txt", [](const fs::path& file) { write_file(file, "a"); });
  set.write(dir / "b.txt", [](const fs::path& file) { write_file(file, "b"); });
  fs::create_directories(dir / "b.txt" / "in the way");  // a rename onto a non-empty folder fails
  EXPECT_THROW(set.commit(), InputError);
  EXPECT_FALSE(fs::exists(dir / "a.txt"));
}

TEST(OutputSet, CheckTargetRefusesWhatCannotBeWrittenAndCreatesNothing) {
  TempDir dir;
  fs::create_directories(dir / "folder.png");
  write_text(dir / "file", "");
  auto refused = [](const fs::path& target, const std::string& why) {
    try {
      OutputSet::check_target("--out", target);
      ADD_FAILURE() << "accepted " << target;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--out " + target.string() + ": " + why), std::string::npos) << e.what();
    }
  };
  refused(dir / "folder.png", "is a folder");
  refused(kFullDisk, "not a regular file");
  refused(dir / "file" / "a.png", (dir / "file").string() + " is not a folder");
  refused("/proc/a.json", "cannot create files in /proc");
  OutputSet::check_target("--out", dir / "new" / "deeper" / "a.png");
  OutputSet::check_target("--out", dir / "a.png");
  EXPECT_FALSE(fs::exists(dir / "new"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 2);
}

}  // namespace
}  // namespace strata
