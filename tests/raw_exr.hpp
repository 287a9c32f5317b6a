#pragma once
// Writes an EXR as any tool may, NaN and Inf included: write_exr refuses those, so tests of what
// reads such files make them with OpenEXR directly.
#include <filesystem>
#include <map>
#include <string>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <strata/core/image.hpp>

namespace strata::testing {

inline void write_raw_exr(const Image& image, const std::filesystem::path& path,
                          const std::map<std::string, std::string>& attributes = {}) {
  Imf::Header header(image.width, image.height);
  const char* names[] = {"R", "G", "B", "A"};
  for (const char* name : names) header.channels().insert(name, Imf::Channel(Imf::FLOAT));
  for (const auto& [name, value] : attributes) header.insert(name, Imf::StringAttribute(value));
  Imf::FrameBuffer buffer;
  auto* base = const_cast<char*>(reinterpret_cast<const char*>(image.pixels.data()));
  for (std::size_t c = 0; c < 4; ++c)
    buffer.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), sizeof(glm::vec4),
                                       sizeof(glm::vec4) * std::size_t(image.width)));
  Imf::OutputFile file(path.c_str(), header);
  file.setFrameBuffer(buffer);
  file.writePixels(image.height);
}

}  // namespace strata::testing
