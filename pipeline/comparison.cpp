#include "pipeline/comparison.h"

#include <cstdio>
#include <utility>

#include "compare/diff_image.h"
#include "src/util/error.h"

namespace shadediff::pipeline {

namespace {

std::string pathOf(const ComparisonFiles& f, const std::string& name) {
    return f.dir.empty() ? name : f.dir + "/" + name;
}

}  // namespace

compare::RgbImage renderPicture(Picture picture, const Frame& ref, const Frame& test,
                                const compare::CompareResult& result,
                                const compare::CompareOptions& options,
                                compare::HeatmapOptions heat, const compare::FlipResult* flip) {
    if (heat.mask.empty()) heat.mask = options.mask;
    if (heat.threads == 0) heat.threads = options.threads;
    switch (picture) {
        case Picture::Heatmap:
            return compare::renderHeatmap(ref, test, result, heat);
        case Picture::ErrorMap:
            return compare::renderErrorMap(ref, test, result, heat);
        case Picture::ScaleBar:
            return compare::renderScaleBar(result, heat, ref.width);
        case Picture::SideBySide:
            return compare::renderSideBySide(ref, test, result, heat);
        case Picture::Attribution:
            return compare::renderAttributionMap(ref, test, result, options);
        case Picture::FlipMap:
            break;
    }
    if (!flip) throw Error(ExitCode::Usage, "compare: a FLIP map needs FLIP (flip=True, --flip)");
    return compare::renderFlipMap(*flip);
}

ComparisonOutputs renderComparisonFiles(const Frame& ref, const Frame& test,
                                        const compare::CompareResult& result,
                                        const compare::CompareOptions& options,
                                        const ComparisonFiles& files,
                                        const compare::FlipResult* flip) {
    ComparisonOutputs out;
    compare::HeatmapOptions heat = files.heat;
    heat.mask = options.mask;
    if (heat.threads == 0) heat.threads = options.threads;
    compare::OutputFiles& recorded = out.files;
    recorded.colormap = heat.signedMap ? "cool-warm" : compare::toString(heat.colormap);
    recorded.signedHeatmap = heat.signedMap;
    recorded.heatmapScale = compare::heatmapScale(result, heat);
    char scale[64];
    std::snprintf(scale, sizeof scale, " (%s, scale %g)", recorded.colormap.c_str(),
                  recorded.heatmapScale);
    auto picture = [&](const std::string& name, Picture kind, const char* note) {
        const std::string path = pathOf(files, name);
        out.writes.push_back(
            {path, note,
             [path, image = renderPicture(kind, ref, test, result, options, heat, flip)] {
                 compare::writeImage(image, path);
             }});
    };
    if (!files.heatmap.empty()) {
        recorded.heatmap = files.heatmap;
        picture(files.heatmap, files.heatmapBar ? Picture::Heatmap : Picture::ErrorMap, scale);
    }
    if (!files.scaleBar.empty()) {
        recorded.scaleBar = files.scaleBar;
        picture(files.scaleBar, Picture::ScaleBar, scale);
    }
    if (!files.sideBySide.empty()) {
        recorded.sideBySide = files.sideBySide;
        picture(files.sideBySide, Picture::SideBySide, "");
    }
    if (!files.attribution.empty()) {
        recorded.attribution = files.attribution;
        picture(files.attribution, Picture::Attribution, "");
    }
    auto difference = [&](const std::string& name, const compare::DifferenceImageOptions& d) {
        const std::string path = pathOf(files, name);
        out.writes.push_back({path, "", [&ref, &test, d, path] {
                                  compare::writeDifferenceImage(ref, test, d, path);
                              }});
    };
    if (!files.difference.empty()) {
        compare::DifferenceImageOptions d;
        d.channels = options.channels;
        d.mask = options.mask;
        recorded.difference = files.difference;
        difference(files.difference, d);
    }
    if (!files.refMinusTest.empty() && (result.max.value != 0 || !files.nonzeroOnly)) {
        compare::DifferenceImageOptions d;
        d.absolute = files.absolute;
        d.scale = files.scale;
        d.channels = options.channels;
        d.luminance = false;
        d.mask = options.mask;
        if (recorded.difference.empty()) recorded.difference = files.refMinusTest;
        difference(files.refMinusTest, d);
    }
    if (flip && !files.flipMap.empty()) picture(files.flipMap, Picture::FlipMap, " (FLIP, magma)");
    if (!files.json.empty()) {
        const std::string path = pathOf(files, files.json);
        out.writes.push_back({path, "", [&result, recordedCopy = recorded, path] {
                                  compare::writeJson(result, recordedCopy, path);
                              }});
    }
    return out;
}

void writeComparisonFiles(const ComparisonOutputs& outputs) {
    for (const ComparisonWrite& w : outputs.writes) w.write();
}

Comparison compareAndWrite(const Frame& ref, const Frame& test,
                           const compare::CompareOptions& options, const ComparisonFiles& files) {
    Comparison c;
    c.result = compare::compareFrames(ref, test, options);
    ComparisonOutputs outputs = renderComparisonFiles(ref, test, c.result, options, files);
    writeComparisonFiles(outputs);
    c.files = std::move(outputs.files);
    return c;
}

}  // namespace shadediff::pipeline
