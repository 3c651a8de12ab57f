#include "stripes/io/memory.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

namespace stripes::io {
namespace {

// A cgroup v2 limit minus its use (0: none or unknown).
std::uint64_t cgroup_room() {
  std::ifstream self("/proc/self/cgroup");
  std::string line, group;
  while (std::getline(self, line))
    if (line.rfind("0::", 0) == 0) group = line.substr(3);
  if (group.empty()) return 0;
  const std::string dir = "/sys/fs/cgroup" + (group == "/" ? std::string() : group);
  std::ifstream max(dir + "/memory.max"), cur(dir + "/memory.current");
  std::string m;
  std::uint64_t limit = 0, used = 0;
  if (!(max >> m) || m == "max" || !(cur >> used)) return 0;
  limit = std::stoull(m);
  return limit > used ? limit - used : 1;
}

}  // namespace

std::uint64_t available_memory() {
  std::uint64_t avail = 0;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::uint64_t kib = 0;
  std::string unit;
  while (meminfo >> key >> kib) {
    std::getline(meminfo, unit);
    if (key == "MemAvailable:") {
      avail = kib * 1024;
      break;
    }
  }
  if (avail == 0) {
    const long pages = ::sysconf(_SC_AVPHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
    if (pages > 0 && size > 0) avail = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(size);
  }
  const std::uint64_t room = cgroup_room();
  if (room > 0) avail = avail > 0 ? std::min(avail, room) : room;
  return avail;
}

}  // namespace stripes::io
