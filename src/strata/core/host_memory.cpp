#include "strata/core/host_memory.hpp"

#include <algorithm>
#include <fstream>

#include <sys/resource.h>
#include <unistd.h>

#include "strata/core/byte_size.hpp"
#include "strata/core/errors.hpp"

namespace strata {

namespace {

// /proc/self/statm: the process's virtual size and its data segment (data + stack), in pages.
struct Usage {
  std::uint64_t virtual_bytes = 0, data_bytes = 0;
};

Usage current_usage(std::uint64_t page) {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size = 0, resident = 0, shared = 0, text = 0, lib = 0, data = 0;
  Usage usage;
  if (statm >> size >> resident >> shared >> text >> lib >> data) usage = {size * page, data * page};
  return usage;
}

// What a limit leaves beside what is used of it; no limit leaves everything.
std::uint64_t left_under(int resource, std::uint64_t used) {
  rlimit limit{};
  if (getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return UINT64_MAX;
  std::uint64_t cap = std::uint64_t(limit.rlim_cur);
  return cap > used ? cap - used : 0;
}

}  // namespace

std::uint64_t host_memory_available() {
  const long page_size = sysconf(_SC_PAGESIZE), pages = sysconf(_SC_PHYS_PAGES);
  const std::uint64_t page = page_size > 0 ? std::uint64_t(page_size) : 4096;
  std::uint64_t physical = pages > 0 ? std::uint64_t(pages) * page : UINT64_MAX;
  Usage usage = current_usage(page);
  return std::min({physical, left_under(RLIMIT_AS, usage.virtual_bytes), left_under(RLIMIT_DATA, usage.data_bytes)});
}

void require_host_memory(std::uint64_t bytes, const std::string& name, const std::string& what) {
  std::uint64_t available = host_memory_available();
  if (bytes <= available) return;
  throw InputError(name + ": " + what + " need " + byte_size_text(bytes) + " of host memory, more than the " +
                   byte_size_text(available) + " available (the least of physical memory, ulimit -v and ulimit -d)");
}

}  // namespace strata
