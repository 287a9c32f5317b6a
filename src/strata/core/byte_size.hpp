#pragma once
// Sizes in messages: the largest of B, KiB, MiB, GiB, TiB that keeps the number at least 1, to four
// significant digits ("512 B", "1 KiB", "2.5 MiB"), so a small size is never rounded up to a large unit.
#include <cstdint>
#include <string>

namespace strata {

std::string byte_size_text(std::uint64_t bytes);

}  // namespace strata
