#include "strata/io/exr_output.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <ImfIO.h>
#include <ImfOutputFile.h>

#include "strata/io/checked_file.hpp"

namespace strata {

namespace {

// OpenEXR's output stream over a CheckedFile; a failed write throws, and the file keeps the errno.
class CheckedExrStream : public Imf::OStream {
 public:
  explicit CheckedExrStream(CheckedFile& file) : Imf::OStream(file.path().c_str()), file_(file) {}
  void write(const char c[], int n) override {
    if (!file_.write(c, std::size_t(n))) throw std::runtime_error("write failed");
  }
  std::uint64_t tellp() override { return file_.tell(); }
  void seekp(std::uint64_t position) override {
    if (!file_.seek(position)) throw std::runtime_error("seek failed");
  }

 private:
  CheckedFile& file_;
};

}  // namespace

void write_exr_file(const std::filesystem::path& path, const Imf::Header& header, const Imf::FrameBuffer& pixels,
                    int rows) {
  CheckedFile file(path);
  try {
    CheckedExrStream stream(file);
    Imf::OutputFile exr(stream, header);
    exr.setFrameBuffer(pixels);
    exr.writePixels(rows);
  } catch (const std::exception& e) {
    std::string what = e.what();  // messages are one line
    std::replace(what.begin(), what.end(), '\n', ' ');
    if (!file.failed()) throw std::runtime_error(path.string() + ": cannot write EXR: " + what);
  }
  file.close();  // throws the first failed write's reason
}

}  // namespace strata
