// shadediff::report — the JSON of `shadediff explore`'s API (docs/explore.md)
// both ways: the state, figures and result documents the page reads, and
// the POST /api/render body it sends, checked field by field.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/explore.h"

namespace shadediff::report {

// The most bytes a POST body may have; more is a BadField naming the limit.
inline constexpr std::size_t kMaxExploreBody = 16 * 1024;

// A request's mistake: the field (JSON path, "body" for the whole) and why.
struct BadField {
    std::string field, message;
};

// GET /api/state: the scene, the size, the parameters `p` and their limits.
nlohmann::ordered_json exploreStateJson(const pipeline::ExploreSession& s,
                                        const pipeline::ExploreParams& p);

// POST /api/render's answer: the figures, the images' URLs (`generation`
// keeps a browser from showing a cached one) and the timings.
nlohmann::ordered_json exploreResultJson(const pipeline::ExploreResult& r,
                                         std::uint64_t generation);

// GET /api/flip's answer: the FLIP mean of generation `generation`'s render
// (LDR-FLIP over the pixels the reference covers; null over none), the
// pixels counted and the milliseconds it took.
nlohmann::ordered_json exploreFlipJson(const pipeline::ExploreSession::Flip& f,
                                       std::uint64_t generation);

// A generation as the `g` query parameter gives it: decimal digits only
// (at most 19); nullopt otherwise.
std::optional<std::uint64_t> parseGeneration(const std::string& text);

// The parameters a POST /api/render body asks for: `current` with the
// fields it names changed (every field optional), a light's position
// within `lightReach` (pipeline::exploreLightBounds). Throws BadField,
// nothing else (fuzz/fuzz_explore.cpp).
pipeline::ExploreParams parseExploreBody(const std::string& body,
                                         const pipeline::ExploreParams& current,
                                         const Bounds& lightReach);

}  // namespace shadediff::report
