// The heatmaps' colour tables: kColormapSize entries over [0, 1], 8-bit sRGB.
// OIIO's magma, viridis and turbo and Moreland's cool-warm (through OIIO's
// knot interpolation), sampled at build time (compare/tools/colormaps_gen.cpp,
// compare/colormap_sampling.h), so drawing a heatmap needs no OIIO.
// Internal to the compare module.
#pragma once

#include <array>
#include <cstdint>

namespace shadediff::compare {

inline constexpr int kColormapSize = 1024;
using ColormapTable = std::array<std::array<std::uint8_t, 3>, kColormapSize>;

// Moreland's "cool to warm" diverging map (Diverging Color Maps for
// Scientific Visualization, 2009), sRGB 8-bit, at 0, 1/8, ..., 1.
inline constexpr std::array<std::array<float, 3>, 9> kCoolWarmKnots = {{{59, 76, 192},
                                                                        {98, 130, 234},
                                                                        {141, 176, 254},
                                                                        {184, 208, 249},
                                                                        {221, 221, 221},
                                                                        {245, 196, 173},
                                                                        {244, 154, 123},
                                                                        {222, 96, 77},
                                                                        {180, 4, 38}}};

// Defined in the generated colormaps.cpp.
extern const ColormapTable kMagmaTable;
extern const ColormapTable kViridisTable;
extern const ColormapTable kTurboTable;
extern const ColormapTable kCoolWarmTable;

// matplotlib's magma as its own 256 entries, 8-bit sRGB (compare/
// colormap_magma256.cpp): the FLIP map's colours, which must match FLIP's
// reference tool to 3/255 where OIIO's interpolated magma is 6/255 away.
using Magma256Table = std::array<std::array<std::uint8_t, 3>, 256>;
extern const Magma256Table kMagma256Table;

}  // namespace shadediff::compare
