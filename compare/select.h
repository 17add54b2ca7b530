// What a comparison looks at: a subset of the channels and a user's mask of
// the pixels (compare --channels, --mask).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "src/image/frame.h"

namespace shadediff::compare {

// "R,G,B", "RGB", "a", "R G" ...: letters from R G B A (any case, any order,
// separated by nothing, commas or spaces) as a bit set (bit c: R G B A).
// Throws Error(Usage) "compare: --channels ...: unknown channel 'X' (use R, G, B, A)"
// for anything else or an empty list.
unsigned parseChannelList(const std::string& list);

// The channel names of a bit set, in R G B A order: {"R", "B"} for 0b101.
std::vector<std::string> channelNames(unsigned channelMask);

// The channel count compareFrames' loop must cover for a selection: 4 when
// alpha is selected, else 3.
inline int loopChannels(unsigned channelMask) { return (channelMask & 8u) ? 4 : 3; }

// Sets the channels outside `channelMask` to 0 in every pixel, so that they
// differ nowhere (CompareOptions::channelMask).
void clearUnselectedChannels(Frame& frame, unsigned channelMask);

// A mask image read with readFrame, width x height: 1 where R, G or B is
// non-zero (a greyscale file: its value), else 0; alpha is not looked at. Throws Error(BadInput)
// "compare: cannot read PATH: ..." and Error(SizeMismatch) "compare: mask
// PATH is WxH, the images are WxH".
std::vector<std::uint8_t> readMaskFile(const std::string& path, int width, int height);

}  // namespace shadediff::compare
