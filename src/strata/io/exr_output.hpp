#pragma once
// Writing an OpenEXR file through a CheckedFile, for the engine's EXR writers (plain and multi-view).
// OpenEXR writes the line offset table in OutputFile's destructor and swallows any error there, so
// the file's own record of the first failed write is what tells; a library error other than I/O
// becomes std::runtime_error "<path>: <what>".
#include <filesystem>

#include <ImfFrameBuffer.h>
#include <ImfHeader.h>

namespace strata {

// Writes rows [0, rows) of `pixels` under `header` to `path`. Throws std::system_error
// "<path>: <reason>" when the file cannot be opened or a write or the close fails.
void write_exr_file(const std::filesystem::path& path, const Imf::Header& header, const Imf::FrameBuffer& pixels,
                    int rows);

}  // namespace strata
