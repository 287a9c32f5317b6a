#pragma once
// How much memory this process may still take, checked before a volume's voxels are allocated: a
// header that declares 16 GiB is refused with a message instead of reaching std::bad_alloc (or the
// kernel's OOM killer) after gigabytes of work.
//
// Thread-safe. Errors are InputError (scene.hpp).
#include <cstdint>
#include <string>

namespace strata {

// Bytes this process may still allocate: the smallest of physical memory, and what the address-space
// and data-segment limits (ulimit -v, ulimit -d: RLIMIT_AS, RLIMIT_DATA) leave beside what it already
// uses. Memory other processes use is not subtracted: the kernel may page or reclaim it.
std::uint64_t host_memory_available();

// Throws InputError "<name>: <what> need <bytes> of host memory, more than the <available> available
// (...)" when `bytes` exceed host_memory_available().
void require_host_memory(std::uint64_t bytes, const std::string& name, const std::string& what);

}  // namespace strata
