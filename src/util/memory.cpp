#include "src/util/memory.h"

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace shadediff {

void adviseHugePages(void* data, std::size_t bytes) {
    constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
    const std::uintptr_t begin =
        (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
    const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
    if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

void keepFreedMemory(std::size_t bytes) {
#if defined(__GLIBC__)
    for (const char* tuning :
         {"MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "GLIBC_TUNABLES"})
        if (std::getenv(tuning)) return;
    const int value = int(std::min<std::size_t>(bytes, std::size_t(1) << 30));
    mallopt(M_MMAP_THRESHOLD, value);
    mallopt(M_TRIM_THRESHOLD, value);
#else
    (void)bytes;
#endif
}

namespace {

// The number after `key` in /proc/meminfo, in bytes (the file says kB); 0 if absent.
std::uint64_t meminfoBytes(const std::string& key) {
    std::ifstream in("/proc/meminfo");
    std::string name;
    std::uint64_t kb = 0;
    std::string unit;
    while (in >> name >> kb) {
        std::getline(in, unit);
        if (name == key + ":") return kb * 1024;
    }
    return 0;
}

// limit - usage of this process's memory cgroup (v2: memory.max and
// memory.current; v1: memory.limit_in_bytes and memory.usage_in_bytes); 0
// without a limit. A container sees its own cgroup at the mount's root, so
// the root is tried when the path from /proc/self/cgroup is not there.
std::uint64_t cgroupHeadroom() {
    std::ifstream self("/proc/self/cgroup");
    std::string line, v2, v1;
    while (std::getline(self, line)) {
        if (line.rfind("0::", 0) == 0) v2 = line.substr(3);
        const std::size_t at = line.find(":memory:");
        if (at != std::string::npos) v1 = line.substr(at + 8);
    }
    auto headroom = [](const std::string& limitPath, const std::string& usagePath) {
        std::ifstream limitFile(limitPath), usageFile(usagePath);
        std::string limitText;
        std::uint64_t usage = 0;
        if (!(limitFile >> limitText) || limitText == "max" || !(usageFile >> usage))
            return std::uint64_t(0);
        const std::uint64_t limit = std::strtoull(limitText.c_str(), nullptr, 10);
        if (limit == 0 || limit >= (std::uint64_t(1) << 62)) return std::uint64_t(0);  // none
        return limit > usage ? limit - usage : std::uint64_t(1);
    };
    std::uint64_t best = 0;
    auto consider = [&best](std::uint64_t h) {
        if (h && (best == 0 || h < best)) best = h;
    };
    for (const std::string& dir :
         {"/sys/fs/cgroup" + (v2 == "/" ? std::string() : v2), std::string("/sys/fs/cgroup")})
        if (!v2.empty()) consider(headroom(dir + "/memory.max", dir + "/memory.current"));
    for (const std::string& dir : {"/sys/fs/cgroup/memory" + (v1 == "/" ? std::string() : v1),
                                   std::string("/sys/fs/cgroup/memory")})
        if (!v1.empty())
            consider(headroom(dir + "/memory.limit_in_bytes", dir + "/memory.usage_in_bytes"));
    return best;
}

}  // namespace

std::uint64_t availableMemoryBytes() {
    std::uint64_t bytes = meminfoBytes("MemAvailable");
    if (bytes == 0) {
        const long pages = ::sysconf(_SC_AVPHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
        if (pages > 0 && size > 0) bytes = std::uint64_t(pages) * std::uint64_t(size);
    }
    if (const std::uint64_t cgroup = cgroupHeadroom(); cgroup && (bytes == 0 || cgroup < bytes))
        bytes = cgroup;
    return bytes;
}

}  // namespace shadediff

namespace shadediff {
namespace {

// A "Vm...:   1234 kB" line of /proc/self/status, in bytes.
std::size_t statusField(const char* key) {
    std::FILE* f = std::fopen("/proc/self/status", "r");
    if (!f) return 0;
    char line[256];
    std::size_t value = 0;
    const std::size_t n = std::strlen(key);
    while (std::fgets(line, sizeof line, f))
        if (std::strncmp(line, key, n) == 0 && line[n] == ':') {
            value = std::size_t(std::strtoull(line + n + 1, nullptr, 10)) * 1024;
            break;
        }
    std::fclose(f);
    return value;
}

}  // namespace

std::size_t residentBytes() { return statusField("VmRSS"); }
std::size_t peakResidentBytes() { return statusField("VmHWM"); }

bool resetPeakResident() {
    std::FILE* f = std::fopen("/proc/self/clear_refs", "w");
    if (!f) return false;
    const bool ok = std::fputs("5", f) >= 0;
    return std::fclose(f) == 0 && ok;
}

}  // namespace shadediff
