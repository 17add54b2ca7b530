// Memory advice for large buffers.
#pragma once

#include <cstddef>
#include <cstdint>

namespace shadediff {

// Asks for transparent huge pages on the 2 MiB-aligned part of a fresh,
// untouched allocation. First-touching memory is most of the cost of filling
// a large image on this kind of machine (a 4096x4096 RGBA float frame is
// 256 MiB); with 2 MiB pages it takes a third to a half less time. Only
// advice: failure changes nothing.
void adviseHugePages(void* data, std::size_t bytes);

// Bytes this process can still allocate without swapping or meeting the OOM
// killer, as far as the system says: Linux's MemAvailable (/proc/meminfo),
// lowered to the headroom of this process's memory cgroup (v2 memory.max -
// memory.current, v1 memory.limit_in_bytes - memory.usage_in_bytes) when it
// has a limit; without MemAvailable, sysconf's free physical pages.
// 0 when nothing can be read (the caller should then not limit).
std::uint64_t availableMemoryBytes();

// Keeps freed blocks of up to `bytes` in the process (glibc: blocks below
// that come from the heap, and up to that much free heap top is kept)
// instead of giving them back to the kernel, so that the next frame reuses
// them rather than page-faulting fresh memory in: a warm render frees and
// allocates the same planes each time. Leaves glibc alone when the user
// set its own malloc tuning (MALLOC_MMAP_THRESHOLD_, MALLOC_TRIM_THRESHOLD_
// or GLIBC_TUNABLES); does nothing outside glibc. Process-wide.
void keepFreedMemory(std::size_t bytes);

}  // namespace shadediff

namespace shadediff {

// Resident memory of this process (Linux /proc/self/status), bytes; 0 where
// unknown.
std::size_t residentBytes();      // VmRSS: now
std::size_t peakResidentBytes();  // VmHWM: the high-water mark
// Resets the high-water mark to the current resident size (Linux >= 4.0:
// "5" written to /proc/self/clear_refs), so that peakResidentBytes()
// measures one phase. Returns false where that is not possible; the mark
// then stays the process's lifetime peak.
bool resetPeakResident();

}  // namespace shadediff
