// Available memory from /proc/meminfo or sysconf (see memory_info.h).
#include "platform/memory_info.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace t2mx::platform {

std::uint64_t available_memory_bytes() {
  if (std::FILE* meminfo = std::fopen("/proc/meminfo", "r")) {
    char line[256];
    unsigned long long kib = 0;
    bool found = false;
    while (!found && std::fgets(line, sizeof(line), meminfo) != nullptr) {
      found =
          std::strncmp(line, "MemAvailable:", 13) == 0 && std::sscanf(line + 13, "%llu", &kib) == 1;
    }
    std::fclose(meminfo);
    if (found) return static_cast<std::uint64_t>(kib) * 1024u;
  }
  const long pages = sysconf(_SC_AVPHYS_PAGES);
  const long page_size = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page_size <= 0) return 0;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_size);
}

}  // namespace t2mx::platform
