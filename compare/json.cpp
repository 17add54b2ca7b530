#include "compare/json.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "src/util/files.h"

namespace shadediff::compare {

namespace {

// ordered_json: keys in the order written here, "schema" first.
using json = nlohmann::ordered_json;

// Finite numbers as they are; infinities and NaN as null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

const char* kChannelNames[4] = {"R", "G", "B", "A"};

json vec(const glm::vec4& v, int channels) {
    json a = json::array();
    for (int c = 0; c < channels; ++c) a.push_back(number(v[c]));
    return a;
}

// A set without finite pixels has no mean, RMS or maximum: null, never 0.
json setStats(const SetStats& s) {
    const bool any = s.finite > 0;
    auto figure = [any](double v) { return any ? json(v) : json(nullptr); };
    return {
        {"pixels", s.pixels},
        {"finite", s.finite},
        {"differing", s.differing},
        {"mean", figure(s.meanError)},
        {"rms", figure(s.rmsError)},
        {"max", any ? json({{"value", s.maxError}, {"x", s.maxX}, {"y", s.maxY}}) : json(nullptr)},
        {"mean_luminance", figure(s.meanLuminanceError)},
        {"over_warn", s.overWarn},
        {"over_fail", s.overFail}};
}

json percentiles(const Percentiles& p) {
    return {{"p50", p.p50}, {"p95", p.p95}, {"p99", p.p99}, {"p99.9", p.p999}};
}

json thresholdCount(const ThresholdCount& t) {
    return {{"threshold", t.threshold}, {"count", t.count}, {"percent", t.percent}};
}

json regionsJson(const CompareResult& r) {
    json out = {{"rule",
                 {{"definition", describeRule(r.regionRule, r.regionsUseDepth)},
                  {"silhouette_depth", r.regionRule.silhouetteDepth},
                  {"uses_depth", r.regionsUseDepth},
                  {"twin", r.regionRule.twin}}}};
    for (int k = 0; k < kRegionCount; ++k) out[toString(Region(k))] = setStats(r.regions[k]);
    return out;
}

json path(const std::string& p) { return p.empty() ? json(nullptr) : json({{"path", p}}); }

}  // namespace

nlohmann::ordered_json toJson(const CompareResult& r, const OutputFiles& outputs) {
    json channels = json::array();
    for (int c = 0; c < 4; ++c)
        if (r.channelMask & (1u << c)) channels.push_back(kChannelNames[c]);
    json attribution = json::object();
    for (int k = 0; k < kCauseCount; ++k) attribution[toString(Cause(k))] = r.causes[k];

    json regions = nullptr;
    json objects = json::array();
    json materials = json::array();
    if (r.hasIds) {
        regions = regionsJson(r);
        for (const ObjectStats& o : r.objects)
            objects.push_back(
                {{"object_id", o.objectId == kNoHit ? json(nullptr) : json(o.objectId)},
                 {"name", o.name},
                 {"material", o.material},
                 {"stats", setStats(o.stats)}});
        for (const MaterialStats& m : r.materials)
            materials.push_back({{"material", m.material}, {"stats", setStats(m.stats)}});
    }

    json heatmap = nullptr;
    if (!outputs.heatmap.empty())
        heatmap = {{"path", outputs.heatmap},
                   {"signed", outputs.signedHeatmap},
                   {"colormap", outputs.colormap},
                   {"scale", outputs.heatmapScale}};

    json doc = {
        {"schema", kJsonSchemaVersion},
        {"reference", {{"label", r.referenceLabel}}},
        {"test", {{"label", r.testLabel}}},
        {"width", r.width},
        {"height", r.height},
        {"channels", channels},
        {"pixels", r.pixels},
        {"masked_out", r.maskedOut},
        {"verdict", toString(r.verdict)},
        {"exit_code", int(r.verdict)},
        {"rule",
         {{"warn_threshold", r.overWarn.threshold},
          {"fail_threshold", r.overFail.threshold},
          {"warn_percent", r.warnPercent},
          {"fail_percent", r.failPercent},
          {"hard_warn", number(r.hardWarn)},
          {"hard_fail", number(r.hardFail)}}},
        {"error",
         {{"mean", r.meanError},
          {"rms", r.rmsError},
          {"psnr", number(r.psnr)},
          {"peak", r.peak},
          {"max",
           {{"value", r.max.value},
            {"x", r.max.x},
            {"y", r.max.y},
            {"channel", kChannelNames[r.max.channel]},
            {"reference", vec(r.max.reference, r.channels)},
            {"test", vec(r.max.test, r.channels)}}}}},
        {"luminance",
         {{"mean_abs", r.meanLuminanceError},
          {"mean_signed", r.meanSignedLuminanceError},
          {"rms", r.rmsLuminanceError},
          {"max",
           {{"value", r.maxLuminanceError}, {"x", r.maxLuminanceX}, {"y", r.maxLuminanceY}}}}},
        {"percentiles",
         {{"pixel_error", percentiles(r.pixelErrorPercentiles)},
          {"luminance_error", percentiles(r.luminanceErrorPercentiles)}}},
        {"over_warn", thresholdCount(r.overWarn)},
        {"over_fail", thresholdCount(r.overFail)},
        {"non_finite",
         {{"reference", r.nonFinite.reference},
          {"test", r.nonFinite.test},
          {"either", r.nonFinite.either},
          {"mismatched", r.nonFinite.mismatched}}},
        {"attribution", attribution},
        {"regions", regions},
        {"objects", objects},
        {"materials", materials},
        {"outputs",
         {{"heatmap", heatmap},
          {"scale_bar", path(outputs.scaleBar)},
          {"difference", path(outputs.difference)},
          {"side_by_side", path(outputs.sideBySide)},
          {"attribution_map", path(outputs.attribution)}}},
    };
    return doc;
}

nlohmann::ordered_json flipJson(const FlipResult& f, const FlipRule& rule,
                                const FlipVerdict& verdict,
                                const std::array<FlipRegionStats, kRegionCount>* regions,
                                const std::string& mapPath) {
    const FlipStats& s = f.stats;
    const bool any = s.pixels > 0;
    auto figure = [any](double v) { return any ? json(v) : json(nullptr); };
    json out = {{"mode", f.hdr ? "hdr" : "ldr"},
                {"ppd", f.ppd},
                {"pixels", s.pixels},
                {"mean", figure(s.mean)},
                {"max", figure(s.max)},
                {"min", figure(s.min)},
                {"weighted_median", figure(s.weightedMedian)},
                {"weighted_quartiles",
                 any ? json::array({s.weightedQuartile1, s.weightedQuartile3}) : json(nullptr)}};
    if (f.hdr) {
        out["tone_mapper"] = toString(f.toneMapper);
        out["start_exposure"] = f.startExposure;
        out["stop_exposure"] = f.stopExposure;
        out["exposures"] = f.exposures;
        out["median_of_positive"] = f.medianOfPositive;
    }
    json percentile = nullptr;
    if (rule.percentile == rule.percentile)
        percentile = {{"percentile", rule.percentile},
                      {"threshold", rule.percentileThreshold},
                      {"value", number(verdict.percentileValue)}};
    out["rule"] = {{"fail_mean", number(rule.failMean)}, {"fail_percentile", percentile}};
    out["failed"] = verdict.failed;
    if (regions) {
        json r = json::object();
        for (int k = 0; k < kRegionCount; ++k) {
            const FlipRegionStats& g = (*regions)[std::size_t(k)];
            r[toString(Region(k))] = {{"pixels", g.pixels},
                                      {"mean", g.pixels ? json(g.mean) : json(nullptr)},
                                      {"max", g.pixels ? json(g.max) : json(nullptr)}};
        }
        out["regions"] = r;
    } else {
        out["regions"] = nullptr;
    }
    out["map"] = path(mapPath);
    return out;
}

std::string toJsonText(const CompareResult& r, const OutputFiles& outputs) {
    return toJson(r, outputs).dump(2) + "\n";
}

void checkJsonPath(const std::string& path) { resolveOutput(path, OutputKind::Text); }

void writeJson(const CompareResult& result, const OutputFiles& outputs, const std::string& path) {
    writeOutput(path, toJsonText(result, outputs), OutputKind::Text);
}

}  // namespace shadediff::compare
