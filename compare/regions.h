// shadediff::compare — the regions: one partition of the pixels of a pair of
// frames by what the two hit, so that shading error and geometry error are
// never mixed, at any tessellation. Every command that reports a region
// (compare, run, sweep, suite, validate) takes it from here. docs/compare.md
// ("Regions") is the definition in prose.
//
// Two 4-neighbours of one frame lie on one surface when they hit the same
// object and their eye-space depths differ by at most
// RegionRule::silhouetteDepth of the larger (both missing is one surface,
// the background). A link between two 4-neighbours that do not lie on one
// surface, in either frame, is a *break*. Then, per pixel, in this order:
// - coverage:       the two frames do not see one surface at the pixel: the
//                   object ids differ (another object, or one misses), or
//                   both hit and the depths differ by more than the jump
//                   (another part of the same object: a handle in one, the
//                   body behind it in the other);
// - silhouette:     the 3x3 neighbourhood holds a break (an object boundary,
//                   or a depth jump: an object occluding itself);
// - background:     both miss;
// - primitive-edge: twin comparisons only (two renders of the same mesh):
//                   the pixel's centre hits different primitives in the two,
//                   a tie-break on a shared triangle edge, decided at the
//                   pixel itself; and a pixel whose nearest surface is
//                   transparent, where the layers seen through it carry no
//                   ids, so a tie-break behind it cannot be ruled out;
// - interior:       the rest. Triangle boundaries, creases and flat facets
//                   inside an object are interior: interpolation across
//                   triangles is what the interior measures.
// Without depth in both frames, breaks are object boundaries only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "src/image/frame.h"

namespace shadediff::compare {

enum class Region : std::uint8_t {
    Coverage = 0,
    Silhouette,
    Interior,
    Background,
    PrimitiveEdge,
};
inline constexpr int kRegionCount = 5;
// "coverage", "silhouette", "interior", "background", "primitive_edge": the
// JSON keys.
const char* toString(Region r);
// "primitive-edge" etc.: the words tables and sentences use.
const char* regionWords(Region r);

struct RegionRule {
    // Largest relative depth difference of two 4-neighbours on one surface.
    double silhouetteDepth = 0.02;
    // The frames render the same mesh: a pixel whose centre hits different
    // primitives is a tie-break (Region::PrimitiveEdge), not interior.
    bool twin = false;
};
inline constexpr double kDefaultSilhouetteDepth = 0.02;

// Throws Error(Usage) unless 0 <= silhouetteDepth < 1 (finite).
void checkRule(const RegionRule& rule);

// "surface: ids and depth jumps over 2% (4-neighbours)", or "surface: ids
// (no depth in both frames)": what the JSON's regions.definition says.
std::string describeRule(const RegionRule& rule, bool depth);

// Both frames carry depth, so the rule uses it.
bool regionsUseDepth(const Frame& ref, const Frame& test);

// The regions of rows [y0, y1) into out[(y - y0) * width + x]. Both frames
// must carry object ids (and primitive ids for a twin rule); `scratch` is
// memory the call may reuse (its contents mean nothing). `transparent`,
// indexed by object id, as CompareOptions::transparentObjects (twins only).
void classifyRows(const Frame& ref, const Frame& test, const RegionRule& rule, int y0, int y1,
                  Region* out, std::vector<std::uint8_t>& scratch,
                  const std::vector<bool>& transparent = {});

// The regions of every pixel, row-major; empty when either frame has no
// object ids. `threads` as in CompareOptions.
std::vector<Region> classifyRegions(const Frame& ref, const Frame& test, const RegionRule& rule,
                                    int threads = 0, const std::vector<bool>& transparent = {});

}  // namespace shadediff::compare
