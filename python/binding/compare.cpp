// shadediff.compare: two frames through compare's one comparison, the
// document `compare --json` writes (compare/json.h), and its pictures as
// numpy images.
#include <algorithm>

#include "compare/compare.h"
#include "compare/flip.h"
#include "compare/images.h"
#include "compare/json.h"
#include "compare/regions.h"
#include "compare/select.h"
#include "pipeline/compare_images.h"
#include "pipeline/comparison.h"
#include "python/binding/binding.h"
#include "python/binding/options.h"
#include "src/util/error.h"

namespace shadediff::python {
namespace {

// One comparison, kept for its pictures: the frames as compared, the
// options and the result.
struct PyComparison {
    std::shared_ptr<const PyFrame> refOwner, testOwner;  // the frames given
    std::optional<Frame> refCopy, testCopy;              // where compare needed other pixels
    std::vector<std::uint8_t> mask;
    compare::CompareOptions options;
    compare::HeatmapOptions heat;
    compare::CompareResult result;
    std::optional<compare::FlipResult> flip;
    nlohmann::ordered_json json;

    const Frame& ref() const { return refCopy ? *refCopy : refOwner->frame; }
    const Frame& test() const { return testCopy ? *testCopy : testOwner->frame; }
};

// A rendered frame's alpha is 1 everywhere; its EXR's alpha is coverage
// (src/image/frame.h, writeFrame). compare sees what `compare` reads from the
// EXR: a copy with alpha 0 where nothing was hit, made only where that
// differs from the frame.
std::optional<Frame> asItsExr(const PyFrame& f, unsigned channelMask) {
    const Frame& frame = f.frame;
    const bool derived =
        frame.hasIds() && std::all_of(frame.rgba.begin(), frame.rgba.end(),
                                      [](const glm::vec4& p) { return p.a == 1.0f; });
    const bool misses = derived && std::find(frame.objectId.begin(), frame.objectId.end(),
                                             kNoHit) != frame.objectId.end();
    if (!misses && !channelMask) return std::nullopt;
    Frame copy = frame;
    if (misses)
        for (std::size_t i = 0; i < copy.pixelCount(); ++i)
            copy.rgba[i].a = copy.objectId[i] == kNoHit ? 0.0f : 1.0f;
    if (channelMask) compare::clearUnselectedChannels(copy, channelMask);
    return copy;
}

// An RgbImage as an H x W x 3 uint8 array that owns its pixels (moved, not copied).
py::array_t<std::uint8_t> rgbArray(compare::RgbImage image) {
    auto* pixels = new std::vector<std::uint8_t>(std::move(image.pixels));
    py::capsule owner(pixels, [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); });
    return py::array_t<std::uint8_t>({image.height, image.width, 3}, pixels->data(), owner);
}

std::vector<std::uint8_t> maskArgument(Options& o, int width, int height) {
    const py::object mask = o.object(opt::kMask);
    if (mask.is_none()) return {};
    if (py::isinstance<py::str>(mask))
        return compare::readMaskFile(mask.cast<std::string>(), width, height);
    auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(mask);
    if (!a || a.ndim() != 2 || a.shape(0) != height || a.shape(1) != width)
        o.fail("mask", "expected a path or an H x W array of the reference's size (" +
                           std::to_string(height) + " x " + std::to_string(width) + ")");
    std::vector<std::uint8_t> bytes(std::size_t(width) * height);
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = a.data()[i] != 0.0f;
    return bytes;
}

compare::FlipOptions flipOptions(Options& o, const PyComparison& c, compare::FlipRule& rule) {
    compare::FlipOptions f;
    f.hdr = c.refOwner->floatColour || c.testOwner->floatColour;
    f.ppd = float(o.number(opt::kPpd, 0));
    const std::string toneMapper = o.text(opt::kFlipToneMapper, "aces");
    const std::optional<compare::ToneMapper> mapper = compare::parseToneMapper(toneMapper);
    if (!mapper)
        o.fail("flip_tonemapper", "expected aces, hable or reinhard, got \"" + toneMapper + "\"");
    f.toneMapper = *mapper;
    if (o.has(opt::kFlipStartExposure))
        f.startExposure = float(o.number(opt::kFlipStartExposure, 0));
    if (o.has(opt::kFlipStopExposure)) f.stopExposure = float(o.number(opt::kFlipStopExposure, 0));
    f.exposures = o.integer(opt::kFlipExposures, 0);
    rule.failMean = o.number(opt::kFailFlipMean, rule.failMean);
    if (o.has(opt::kFailFlipPercentile))
        compare::parseFlipPercentileRule(o.text(opt::kFailFlipPercentile, ""), rule);
    f.threads = c.options.threads;
    f.mask = c.mask;
    return f;
}

void readRule(Options& o, compare::CompareOptions& options) {
    options.warnThreshold = o.number(opt::kWarn, 1e-6);
    options.failThreshold = o.number(opt::kFail, 1e-6);
    options.warnPercent = o.number(opt::kWarnPercent, 0);
    options.failPercent = o.number(opt::kFailPercent, 0);
    options.hardWarn = o.number(opt::kHardWarn, kInfinity);
    options.hardFail = o.number(opt::kHardFail, kInfinity);
    options.regions.silhouetteDepth =
        o.number(opt::kSilhouetteDepth, compare::kDefaultSilhouetteDepth);
    options.regions.twin = o.flag(opt::kTwin);
    options.threads = o.integer(opt::kThreads, 0);
}

std::shared_ptr<PyComparison> comparePair(std::shared_ptr<const PyFrame> ref,
                                          std::shared_ptr<const PyFrame> test, py::kwargs kwargs) {
    Options o("compare", kwargs);
    auto c = std::make_shared<PyComparison>();
    c->refOwner = ref;
    c->testOwner = test;
    readRule(o, c->options);
    const std::string channels = o.text(opt::kChannels, "");
    const unsigned channelMask = channels.empty() ? 0u : compare::parseChannelList(channels);
    c->mask = maskArgument(o, ref->frame.width, ref->frame.height);
    const std::string colormap = o.text(opt::kColormap, "magma");
    if (colormap != "magma" && colormap != "viridis" && colormap != "turbo")
        o.fail("colormap", "expected magma, viridis or turbo, got \"" + colormap + "\"");
    c->heat.colormap = colormap == "viridis" ? compare::Colormap::Viridis
                       : colormap == "turbo" ? compare::Colormap::Turbo
                                             : compare::Colormap::Magma;
    c->heat.signedMap = o.flag(opt::kSigned);
    c->heat.scale = o.number(opt::kHeatmapMax, 0);
    compare::FlipRule rule;
    const bool flip = o.flag(opt::kCompareFlip);
    const compare::FlipOptions flipOpts = flipOptions(o, *c, rule);
    o.finish();

    compare::CompareOptions& options = c->options;
    options.channels = channelMask ? compare::loopChannels(channelMask)
                                   : (ref->hasAlpha || test->hasAlpha ? 4 : 3);
    options.channelMask = channelMask;
    options.referenceLabel = ref->label;
    options.testLabel = test->label;
    options.mask = c->mask;
    c->heat.threads = options.threads;
    c->heat.mask = c->mask;
    {
        py::gil_scoped_release release;
        c->refCopy = asItsExr(*ref, channelMask);
        c->testCopy = asItsExr(*test, channelMask);
        c->result = compare::compareFrames(c->ref(), c->test(), options);
        compare::OutputFiles outputs;
        outputs.colormap = c->heat.signedMap ? "cool-warm" : colormap;
        outputs.signedHeatmap = c->heat.signedMap;
        outputs.heatmapScale = compare::heatmapScale(c->result, c->heat);
        std::optional<pipeline::FlipOutcome> flipped;
        if (flip || rule.any()) {
            // compare's FLIP (its --flip): the figures, the rule, per region.
            flipped = pipeline::flipPair(c->ref(), c->test(), flipOpts, rule, options);
            if (flipped->verdict.failed) c->result.verdict = compare::Verdict::Fail;
        }
        c->json = pipeline::comparisonDocument(c->result, outputs, flipped ? &*flipped : nullptr,
                                               rule, "", nullptr);
        if (flipped) c->flip = std::move(flipped->result);
    }
    return c;
}

}  // namespace

void bindCompare(py::module_& m) {
    py::class_<PyComparison, std::shared_ptr<PyComparison>>(m, "NativeComparison")
        .def("json", [](const PyComparison& c) { return fromJson(c.json); })
        .def(
            "heatmap",
            [](const PyComparison& c, bool bar) {
                compare::RgbImage image;
                {
                    py::gil_scoped_release release;
                    image = pipeline::renderPicture(
                        bar ? pipeline::Picture::Heatmap : pipeline::Picture::ErrorMap, c.ref(),
                        c.test(), c.result, c.options, c.heat);
                }
                return rgbArray(std::move(image));
            },
            py::arg("bar") = false)
        .def("scale_bar",
             [](const PyComparison& c) {
                 return rgbArray(pipeline::renderPicture(pipeline::Picture::ScaleBar, c.ref(),
                                                         c.test(), c.result, c.options, c.heat));
             })
        .def("side_by_side",
             [](const PyComparison& c) {
                 py::gil_scoped_release release;
                 compare::RgbImage image = pipeline::renderPicture(
                     pipeline::Picture::SideBySide, c.ref(), c.test(), c.result, c.options, c.heat);
                 py::gil_scoped_acquire acquire;
                 return rgbArray(std::move(image));
             })
        .def("attribution",
             [](const PyComparison& c) {
                 compare::RgbImage image;
                 {
                     py::gil_scoped_release release;
                     image = pipeline::renderPicture(pipeline::Picture::Attribution, c.ref(),
                                                     c.test(), c.result, c.options, c.heat);
                 }
                 return rgbArray(std::move(image));
             })
        .def("causes",
             [](const PyComparison& c) {
                 const std::vector<compare::Cause> causes =
                     compare::attributePixels(c.ref(), c.test(), c.options);
                 py::array_t<std::uint8_t> a({c.result.height, c.result.width});
                 std::transform(causes.begin(), causes.end(), a.mutable_data(),
                                [](compare::Cause k) { return std::uint8_t(k); });
                 return a;
             })
        .def("flip_map", [](const PyComparison& c) -> py::object {
            if (!c.flip) return py::none();
            return py::array_t<float>({c.result.height, c.result.width}, c.flip->map.data());
        });
    m.def("compare", &comparePair, py::arg("ref"), py::arg("test"));
    py::list causes;
    for (int k = 0; k < compare::kCauseCount; ++k)
        causes.append(compare::toString(compare::Cause(k)));
    m.attr("CAUSES") = causes;
}

}  // namespace shadediff::python
