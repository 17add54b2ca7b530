// The commands' options, one entry each, for both front ends: the command
// line (cli/) takes an entry as --NAME (and -L where it has a letter), the
// Python module (python/) as the keyword NAME with '-' written '_' (or its
// own `keyword`). An entry holds what both must agree on: the name, the help
// text, the range of a number and the default --help shows. Each front end
// checks a value against the entry's range, so a value one refuses the
// other refuses in the same words ("must be [1..1024], got 0").
// Plain data: no parsing here (cli/commands.h, python/binding/options.h).
#pragma once

#include <limits>
#include <string>

namespace shadediff::pipeline {

struct OptionSpec {
    static constexpr double kBig = std::numeric_limits<double>::max();
    const char* name;               // long name, e.g. "silhouette-depth"
    const char* help;               // one line for --help
    double lo = -kBig, hi = kBig;   // a number's range (a whole number's too)
    bool openLow = false;           // lo itself is refused
    bool allowInfinity = false;     // inf is accepted ("no limit")
    const char* shown = nullptr;    // the default --help shows; none when the help says it
    char letter = 0;                // the command line's short form ('o': -o)
    const char* keyword = nullptr;  // Python's name where it is not NAME with '_'
};

// The entry's range as --help shows it: "[1..1024]", "(0..1]", ">=0", ">0",
// "<=5", or "NUMBER" for any finite number.
std::string rangeText(const OptionSpec& spec);

// What is wrong with the value `x` (as the user wrote it: `text`) for the
// entry, or "" when it is in range: "must be [1..1024], got 0", "must be
// finite, got inf" (nan is the caller's: it is not a number).
std::string rangeProblem(const OptionSpec& spec, double x, const std::string& text);

namespace options {
using Spec = OptionSpec;

// ---- Shared by several commands.
inline constexpr Spec kGlBackend{.name = "gl-backend",
                                 .help = "Headless GL for the rasterizer",
                                 .shown = "osmesa",
                                 .keyword = "backend"};
inline constexpr Spec kThreads{
    .name = "threads", .help = "Worker threads (default: all cores)", .lo = 1, .hi = 1024};
inline constexpr Spec kSilhouetteDepth{
    .name = "silhouette-depth",
    .help =
        "Neighbouring pixels lie on one surface when their depths differ by at most this "
        "fraction of the larger (default 0.02)",
    .lo = 0,
    .hi = 0.999999};
inline constexpr Spec kModes{.name = "modes", .help = "Raster modes (default: flat,gouraud,phong)"};
inline constexpr Spec kSize{.name = "size", .help = "Image size WxH (default: the scene's)"};
inline constexpr Spec kMsaa{.name = "msaa",
                            .help = "Rasterizer samples per pixel (default: the scene's)",
                            .lo = 1,
                            .hi = 16};
inline constexpr Spec kOutputFolder{.name = "output", .help = "Output folder", .letter = 'o'};
inline constexpr Spec kJunit{.name = "junit", .help = "Also write the JUnit XML here (- = stdout)"};
inline constexpr Spec kJobs{.name = "jobs",
                            .help = "Cases run at once; the thread budget is split over them",
                            .lo = 1,
                            .hi = 256,
                            .shown = "1"};

// ---- render
inline constexpr Spec kRenderOutput{
    .name = "output",
    .help =
        "Output image by extension: .exr (float, AOVs, metadata), .png/.bmp (8-bit sRGB "
        "RGBA), .jpg/.jpeg (8-bit sRGB RGB), .tif/.tiff (float RGBA), .hdr (RGBE RGB); "
        "anything else is a usage error",
    .letter = 'o'};
inline constexpr Spec kRenderer{.name = "renderer", .help = "Renderer", .shown = "raytrace"};
inline constexpr Spec kShading{.name = "shading", .help = "Shading mode (default: the scene's)"};
inline constexpr Spec kReflection{.name = "reflection",
                                  .help = "Reflection model (default: the scene's)"};
inline constexpr Spec kInterpolation{.name = "interpolation",
                                     .help = "Gouraud colour interpolation (default: the scene's)"};
inline constexpr Spec kRenderSpp{
    .name = "spp", .help = "Ray-traced samples per pixel", .lo = 1, .hi = 4096};
inline constexpr Spec kTime{
    .name = "time",
    .help = "Print timings: raytrace scene build / render; raster setup / draw / readback"};

// ---- run
inline constexpr Spec kRunThreshold{
    .name = "threshold",
    .help = "Pixel error counted as differing in the summary (linear units)",
    .lo = 0,
    .openLow = true,
    .shown = "0.01"};
inline constexpr Spec kRunSpp{.name = "spp",
                              .help =
                                  "Samples per pixel of the supersampled reference (pixel "
                                  "error)",
                              .lo = 1,
                              .hi = 1024,
                              .shown = "16"};
inline constexpr Spec kFailTwin{
    .name = "fail-twin",
    .help =
        "Exit 2 when a mode's interior max error against its ray-traced twin exceeds T "
        "(default 1e-3: 7x the largest measured on llvmpipe)",
    .lo = 0,
    .shown = "0.001"};
inline constexpr Spec kFailReference{
    .name = "fail-reference",
    .help =
        "T or MODE=T (repeatable): exit 2 when a mode's interior max shading error against "
        "the exact reference exceeds T"};
inline constexpr Spec kRunFlip{
    .name = "flip",
    .help =
        "Also HDR-FLIP of each mode against the exact reference: a FLIP mean column, "
        "run.json's vs_reference.flip, MODE-vs-reference-flip.png"};

// ---- sweep
inline constexpr Spec kSweepOutput{
    .name = "output", .help = "Output folder (the reference cache is DIR/cache)", .letter = 'o'};
inline constexpr Spec kVary{
    .name = "vary",
    .help =
        "KEY=V1,V2,... (repeatable); keys: renderer (raster, raytrace), shading, reflection, "
        "tessellation (factor on every primitive's segments), msaa, spp, size (WxH). "
        "Default: shading=flat,gouraud,phong tessellation=1,2,4,8,16 on the rasterizer"};
inline constexpr Spec kTargetError{
    .name = "target-error",
    .help = "Print the cheapest configuration whose error is at most E (exit 2 if none)",
    .lo = 0};
inline constexpr Spec kTargetMetric{
    .name = "target-metric",
    .help =
        "The error --target-error reads (rmse...percent-over: pixel error, all pixels; "
        "interior-*: shading error, interior; flip-mean: HDR-FLIP against the supersampled "
        "reference, computed only then or with --flip)",
    .shown = "rmse"};
inline constexpr Spec kSweepFlip{
    .name = "flip",
    .help =
        "Also HDR-FLIP of each configuration against the supersampled reference: a "
        "flip_mean column in sweep.csv, \"flip\" in sweep.json"};
inline constexpr Spec kRepeat{.name = "repeat",
                              .help = "Timed frames per configuration, after one warm-up",
                              .lo = 1,
                              .hi = 1000,
                              .shown = "5"};
inline constexpr Spec kReferenceSpp{.name = "reference-spp",
                                    .help = "Samples per pixel of the pixel-error reference",
                                    .lo = 1,
                                    .hi = 256,
                                    .shown = "16"};
inline constexpr Spec kReferenceTessellation{
    .name = "reference-tessellation",
    .help =
        "Tessellation factor of the references' scene (default 1; exact surfaces do not "
        "depend on it)",
    .lo = 0,
    .openLow = true};
inline constexpr Spec kSweepThreshold{.name = "threshold",
                                      .help = "Pixel error counted in % over (linear units)",
                                      .lo = 0,
                                      .openLow = true,
                                      .shown = "0.01"};
inline constexpr Spec kSweepSize{
    .name = "size", .help = "Image size WxH unless --vary size (default: the scene's)"};

// ---- compare: idiff's thresholds
inline constexpr Spec kWarn{
    .name = "warn",
    .help = "Warn threshold on a pixel's max channel error (linear; idiff -warn)",
    .lo = 0,
    .shown = "1e-06"};
inline constexpr Spec kFail{
    .name = "fail",
    .help = "Fail threshold on a pixel's max channel error (linear; idiff -fail)",
    .lo = 0,
    .shown = "1e-06"};
inline constexpr Spec kWarnPercent{.name = "warn-percent",
                                   .help =
                                       "Percentage of pixels allowed over --warn (idiff "
                                       "-warnpercent)",
                                   .lo = 0,
                                   .hi = 100,
                                   .shown = "0"};
inline constexpr Spec kFailPercent{
    .name = "fail-percent",
    .help =
        "Percentage of pixels allowed over --fail, and failing the perceptual test (idiff "
        "-failpercent)",
    .lo = 0,
    .hi = 100,
    .shown = "0"};
inline constexpr Spec kHardWarn{.name = "hard-warn",
                                .help = "Warn if any channel error exceeds this (idiff -hardwarn)",
                                .lo = 0,
                                .allowInfinity = true};
inline constexpr Spec kHardFail{.name = "hard-fail",
                                .help = "Fail if any channel error exceeds this (idiff -hardfail)",
                                .lo = 0,
                                .allowInfinity = true};
// compare: which pixels and channels, and how regions are drawn
inline constexpr Spec kChannels{
    .name = "channels",
    .help =
        "Compare only these channels, e.g. RGB, A, R,G (default: RGBA when either file has "
        "alpha, else RGB)"};
inline constexpr Spec kMask{
    .name = "mask",
    .help = "Compare only the pixels where this image (REF's size) is non-zero in R, G or B"};
inline constexpr Spec kTwin{
    .name = "twin",
    .help =
        "The images render the same mesh: a pixel whose centre hits different primitives is "
        "a tie-break (primitive-edge), not interior"};
inline constexpr Spec kPerceptual{
    .name = "perceptual",
    .help =
        "Also count the pixels Yee's perceptual metric finds visible (OIIO compare_Yee, as "
        "idiff -p); more than --fail-percent of them fail",
    .letter = 'p'};
// compare: what is printed and written
inline constexpr Spec kQuiet{
    .name = "quiet", .help = "Print nothing; the exit code is the verdict", .letter = 'q'};
inline constexpr Spec kVerbose{.name = "verbose",
                               .help = "Accepted for idiff's sake: every figure is always printed",
                               .letter = 'v'};
inline constexpr Spec kHeatmap{.name = "heatmap",
                               .help = "Write the error heatmap at the images' size (.png)"};
inline constexpr Spec kHeatmapBar{
    .name = "heatmap-bar",
    .help = "Put the scale bar and caption under the heatmap (the image gets taller)"};
inline constexpr Spec kScaleBar{
    .name = "scale-bar",
    .help = "Write the heatmap's scale bar and caption as their own image (.png)"};
inline constexpr Spec kSigned{
    .name = "signed",
    .help = "Heatmap of the signed luminance error (blue: test darker, red: brighter)"};
inline constexpr Spec kColormap{
    .name = "colormap", .help = "Colour map of the unsigned heatmap", .shown = "magma"};
inline constexpr Spec kHeatmapMax{
    .name = "heatmap-max",
    .help = "Error at the top of the heatmap scale (default: p99.9, rounded up)",
    .lo = 0,
    .openLow = true};
inline constexpr Spec kDiff{
    .name = "diff",
    .help =
        "Write |TEST - REF| per compared channel plus Y, the luminance difference, as float "
        "at the images' size (.exr)"};
inline constexpr Spec kRefMinusTest{
    .name = "",
    .help =
        "idiff's difference image: REF - TEST per compared channel (-abs: absolute, -scale: "
        "times a factor), float (.exr, .tif)",
    .letter = 'o'};
inline constexpr Spec kAbs{.name = "abs", .help = "-o writes |REF - TEST| (idiff -abs)"};
inline constexpr Spec kScale{
    .name = "scale", .help = "-o multiplies the difference by this (idiff -scale)", .shown = "1"};
inline constexpr Spec kDiffNonzeroOnly{
    .name = "diff-nonzero-only", .help = "-o writes nothing when the images are equal (idiff -od)"};
inline constexpr Spec kSideBySide{.name = "side-by-side",
                                  .help = "Write reference | test | heatmap with captions (.png)"};
inline constexpr Spec kAttribution{
    .name = "attribution",
    .help = "Write the attribution map: the cause of each pixel's difference (.png)"};
inline constexpr Spec kCompareJson{
    .name = "json",
    .help =
        "Write every figure as JSON (schema shadediff-compare/2; - is stdout, the text "
        "summary then on stderr)"};
inline constexpr Spec kAovs{
    .name = "aovs",
    .help =
        "A shadediff EXR of the same view whose ids, depth and normals both images use "
        "(masks and attribution for a test image from elsewhere)"};
// compare: FLIP (compare/flip.h)
inline constexpr Spec kCompareFlip{
    .name = "flip",
    .help =
        "Also report FLIP (NVIDIA's perceptual difference, HPG 2020): LDR-FLIP for 8-bit "
        "images, HDR-FLIP when either holds float colour"};
inline constexpr Spec kFlipMap{
    .name = "flip-map",
    .help = "Write the FLIP error map in magma, as NVIDIA's flip tool (.png; implies --flip)"};
inline constexpr Spec kPpd{
    .name = "ppd",
    .help =
        "FLIP's pixels per degree of visual angle (default 67.02: 0.7 m from a 0.7 m wide "
        "3840-pixel monitor)",
    .lo = 0,
    .openLow = true};
inline constexpr Spec kFlipToneMapper{
    .name = "flip-tonemapper", .help = "HDR-FLIP's tone mapper", .shown = "aces"};
inline constexpr Spec kFlipStartExposure{
    .name = "flip-start-exposure",
    .help =
        "HDR-FLIP's first exposure, stops (default: from the reference's maximum "
        "luminance)"};
inline constexpr Spec kFlipStopExposure{
    .name = "flip-stop-exposure",
    .help = "HDR-FLIP's last exposure, stops (default: from the reference's median luminance)"};
inline constexpr Spec kFlipExposures{
    .name = "flip-exposures",
    .help = "HDR-FLIP's number of exposures (default: max(2, ceil(stop - start)))",
    .lo = 2,
    .hi = 1000};
inline constexpr Spec kFailFlipMean{.name = "fail-flip-mean",
                                    .help = "Fail when the mean FLIP exceeds this (implies --flip)",
                                    .lo = 0,
                                    .hi = 1};
inline constexpr Spec kFailFlipPercentile{
    .name = "fail-flip-percentile",
    .help =
        "P:T: fail when FLIP's weighted percentile P (0-100, as the flip tool's weighted "
        "median and quartiles) exceeds T (implies --flip)"};

// ---- validate
inline constexpr Spec kFragment{
    .name = "fragment",
    .help =
        "The fragment stage (GLSL, you write main()); with --bindings: the program's, in "
        "place of the bindings' \"fragment\""};
inline constexpr Spec kVertex{
    .name = "vertex",
    .help =
        "A vertex stage (Gouraud-style: validated in gouraud mode); with --bindings: the "
        "program's, in place of the bindings' \"vertex\""};
inline constexpr Spec kBindings{
    .name = "bindings",
    .help =
        "A bindings file (shadediff-bindings/1): validate a complete program as written, "
        "its names mapped to shadediff's quantities"};
inline constexpr Spec kValidateJson{.name = "json",
                                    .help = "Write validate.json's content here ('-': stdout)"};
inline constexpr Spec kValidateOutput{.name = "output",
                                      .help = "Folder for report.html, validate.json and images",
                                      .letter = 'o',
                                      .keyword = "out_dir"};
inline constexpr Spec kValidateReflection{
    .name = "reflection",
    .help = "The model the shader implements: phong or blinn-phong (default: the scene's)"};
inline constexpr Spec kProbeSize{
    .name = "probe-size", .help = "Probe image side in pixels", .lo = 16, .hi = 512, .shown = "64"};
inline constexpr Spec kSubmissions{
    .name = "submissions",
    .help =
        "A class: a glob of folders ('DIR/*', quoted), each with the files the bindings "
        "name; each validated in its own process"};
inline constexpr Spec kClassJobs{.name = "jobs",
                                 .help = "With --submissions: submissions run at once",
                                 .lo = 1,
                                 .hi = 256,
                                 .shown = "1"};
inline constexpr Spec kTimeout{.name = "timeout",
                               .help = "With --submissions: seconds one submission may take",
                               .lo = 0.1,
                               .hi = 86400,
                               .shown = "60"};
inline constexpr Spec kClassJunit{
    .name = "junit", .help = "With --submissions: also write the JUnit XML here (- = stdout)"};

// ---- suite
inline constexpr Spec kUpdate{
    .name = "update",
    .help = "Write the goldens of \"against\": \"golden\" cases, listing what changed"};
inline constexpr Spec kFilter{.name = "filter", .help = "Only cases whose name matches this regex"};
inline constexpr Spec kFailingImagesOnly{
    .name = "failing-images-only",
    .help = "Write images and compare JSON for failing cases only (default: every case)"};
inline constexpr Spec kList{.name = "list", .help = "Print the cases (after expansion) and exit"};
inline constexpr Spec kSuiteJson{.name = "json", .help = "Also write suite.json here (- = stdout)"};
inline constexpr Spec kSuiteSpp{
    .name = "spp",
    .help = "Samples per pixel of the supersampled reference (metric pixel)",
    .lo = 1,
    .hi = 1024,
    .shown = "16"};

// ---- animate
inline constexpr Spec kFrames{
    .name = "frames", .help = "Frames in the sequence", .lo = 1, .hi = 10000, .shown = "72"};
inline constexpr Spec kOrbit{
    .name = "orbit",
    .help = "What turns 360 degrees about the scene's up axis over the frames",
    .shown = "light"};
inline constexpr Spec kLight{.name = "light",
                             .help = "The light --orbit light turns (index, from 0)",
                             .lo = 0,
                             .hi = 1000000,
                             .shown = "0"};
inline constexpr Spec kRamp{
    .name = "ramp",
    .help =
        "PARAM=FROM:TO (repeatable), linear over the frames; PARAM: tessellation, "
        "material.NAME.ns, material.NAME.roughness, light.I.intensity (a factor)"};
inline constexpr Spec kFps{
    .name = "fps", .help = "Video frames per second", .lo = 1, .hi = 120, .shown = "24"};
inline constexpr Spec kVideo{
    .name = "video", .help = "Video: mp4 (H.264), webm (VP9) or gif", .shown = "mp4"};
inline constexpr Spec kAnimateSize{.name = "size",
                                   .help = "Size of each render WxH (default: the scene's)"};
inline constexpr Spec kExr{.name = "exr",
                           .help = "Also each render as EXR (frames/frame-K-reference.exr, ...)"};
inline constexpr Spec kAnimateFlip{
    .name = "flip",
    .help =
        "Also HDR-FLIP of each mode against the reference: figures.csv's flip_mean (empty "
        "without)"};
inline constexpr Spec kHeatmapScale{
    .name = "heatmap-scale",
    .help = "The error at the top of every frame's heatmaps (linear units)",
    .lo = 0,
    .openLow = true,
    .shown = "0.25"};

inline constexpr Spec kEncodeVideo{.name = "video",
                                   .help = "mp4, webm or gif (default: as animate was told)"};
inline constexpr Spec kEncodeFps{
    .name = "fps", .help = "Frames per second (default: as animate was told)", .lo = 1, .hi = 120};

// ---- stability, check, scene from, texture
inline constexpr Spec kStabilityJson{
    .name = "json", .help = "Write the table as JSON (- is stdout, the table on stderr)"};
inline constexpr Spec kCheckJson{
    .name = "json",
    .help = "As JSON (schema shadediff-check/1); loader warnings still go to stderr"};
inline constexpr Spec kRecipe{
    .name = "recipe",
    .help =
        "Write \"camera\": {\"frame\": \"all\"} and \"lights\": \"rig\" instead of the "
        "computed camera and lights"};
inline constexpr Spec kTextureOutput{
    .name = "output", .help = "Image file; the format by extension (.bmp, .png...)", .letter = 'o'};

// ---- explore
inline constexpr Spec kPort{
    .name = "port", .help = "TCP port (0: any free port)", .lo = 0, .hi = 65535, .shown = "8765"};
inline constexpr Spec kHost{.name = "host",
                            .help = "Address to listen on (another lets other machines in)",
                            .shown = "127.0.0.1"};

}  // namespace options
}  // namespace shadediff::pipeline
