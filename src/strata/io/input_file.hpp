#pragma once
// Opening the files Strata reads: scenes, volume files, their sidecars and detached data files, the
// steps of a series, images. Each must be a regular file, or a symbolic link to one: opening a FIFO
// blocks until something writes to it (forever, usually), a device such as /dev/zero never ends, and a
// folder or a socket is not a file. Every reader opens its input through these, so that each kind of
// non-file gets the same one-line message.
//
// The file's type is checked before it is opened (by its status, following links), so nothing blocks.
// Thread-safe. Errors are InputError (scene.hpp): "<name>: cannot open <what>: <why>".
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace strata {

// Throws InputError naming `name` (how messages name the file) when `file` is missing or is not a
// regular file: "v.raw: cannot open volume file: not a regular file (a FIFO)". `what` says what the
// file is to the reader: "volume file", "scene file", "sidecar file", "image".
void require_input_file(const std::filesystem::path& file, const std::string& name, const std::string& what);

// require_input_file, then the file opened for binary reading; an open that fails is an InputError.
std::ifstream open_input_file(const std::filesystem::path& file, const std::string& name, const std::string& what);

// The size of a file that passes require_input_file.
std::uint64_t input_file_size(const std::filesystem::path& file, const std::string& name, const std::string& what);

// The whole of a file that passes require_input_file (a scene, a sidecar: small text files).
std::string read_input_file(const std::filesystem::path& file, const std::string& name, const std::string& what);

}  // namespace strata
