// Memory advice for large buffers.
#pragma once

#include <cstddef>

namespace shadediff {

// Asks for transparent huge pages on the 2 MiB-aligned part of a fresh,
// untouched allocation. First-touching memory is most of the cost of filling
// a large image on this kind of machine (a 4096x4096 RGBA float frame is
// 256 MiB); with 2 MiB pages it takes a third to a half less time. Only
// advice: failure changes nothing.
void adviseHugePages(void* data, std::size_t bytes);

}  // namespace shadediff
