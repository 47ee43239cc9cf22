#pragma once
// The memory a plugin may plan to allocate in configure(), so that a size
// inside a key's range that cannot be allocated is a ConfigError naming the
// key and the bytes needed, not a std::bad_alloc later (docs/reliability.md).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "qplan/params.hpp"

namespace qplan {

/// The limit: the machine's physical memory, sysconf(_SC_PHYS_PAGES) x page
/// size (0 when the system does not report it, meaning no limit).
inline double memoryLimitBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page_size <= 0) return 0.0;
  return static_cast<double>(pages) * static_cast<double>(page_size);
}

/// "12.3 GB" style, for messages.
inline std::string formatBytes(double bytes) {
  const char* units[] = {"bytes", "KB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 5) {
    bytes /= 1000.0;
    ++u;
  }
  char text[64];
  std::snprintf(text, sizeof text, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return text;
}

/// Throws ConfigError at `key`'s location when `bytes` (what `what` needs)
/// exceed memoryLimitBytes(): "<file:line>: <path.key>: <what> needs N bytes,
/// more than the M bytes of physical memory". Doubles, so that products of
/// sizes cannot overflow.
inline void requireMemory(const Params& params, const std::string& key, double bytes,
                          const std::string& what) {
  const double limit = memoryLimitBytes();
  if (limit <= 0.0 || bytes <= limit) return;
  params.fail(key, what + " needs " + formatBytes(bytes) + ", more than the " + formatBytes(limit) +
                       " of physical memory");
}

}  // namespace qplan
