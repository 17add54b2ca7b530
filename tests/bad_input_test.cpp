// The bad-input corpus (tests/corpus): every broken input gets its exit code
// (docs/design.md), a message with FILE:LINE where known, no signal, an answer
// within 10 s, and no output file created or overwritten.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "src/util/clock.h"

namespace {

namespace fs = std::filesystem;

struct BadInput {
    const char* name;
    const char* args;  // after "shadediff"; CORPUS and OUT are replaced
    int exitCode;
    const char* message;      // a fragment of stderr (CORPUS replaced)
    const char* env = "";     // VAR=VALUE ... set for the command (resource limits)
    const char* absent = "";  // a fragment stderr must not hold (a second warning)
};

const BadInput kCorpus[] = {
    {"ObjTruncatedMidLine", "render CORPUS/obj-truncated-mid-line.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-truncated-mid-line.obj:5:1: vertex position needs 3 values, got 2"},
    {"ObjBinaryGarbage", "render CORPUS/obj-binary-garbage.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-binary-garbage.obj:2:"},
    {"ObjZeroIndex", "render CORPUS/obj-zero-index.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-zero-index.obj:4:3: face index 0 is invalid"},
    {"ObjIndexOutOfRange", "render CORPUS/obj-index-out-of-range.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-index-out-of-range.obj:4:7: face index 4 out of range (3 vertices defined)"},
    {"ObjRelativeIndexOutOfRange",
     "render CORPUS/obj-relative-index-out-of-range.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-relative-index-out-of-range.obj:4:9: face index -4 out of range"},
    {"ObjNormalIndexOutOfRange",
     "render CORPUS/obj-normal-index-out-of-range.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-normal-index-out-of-range.obj:5:16: face normal index 2 out of range (1 normals "
     "defined)"},
    {"ObjNormalsNotDefinedIsAWarning", "check CORPUS/obj-normals-not-defined.scene.json", 0,
     "warning: CORPUS/obj-normals-not-defined.obj:5:6: 3 face vertices name normals but the file "
     "defines none before them; those indices are ignored and normals computed"},
    {"ObjNanCoordinate", "render CORPUS/obj-nan-coordinate.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-nan-coordinate.obj:2:3: vertex position is not finite: \"nan\""},
    {"ObjInfCoordinate", "render CORPUS/obj-inf-coordinate.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-inf-coordinate.obj:2:5: vertex position is not finite: \"inf\""},
    {"ObjMissingComponent", "render CORPUS/obj-missing-component.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-missing-component.obj:2:1: vertex position needs 3 values, got 2"},
    {"ObjHugeIndex", "render CORPUS/obj-huge-index.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-huge-index.obj:4:7: face index 99999999999999999999 out of range"},
    // One rule for every format: a model file without a triangle is bad input.
    {"ObjEmpty", "render CORPUS/obj-empty.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-empty.scene.json:3:30: /objects/0/file: mesh CORPUS/obj-empty.obj has no "
     "triangles"},
    {"PlyEmpty", "render CORPUS/ply-empty.ply -o OUT/out.png", 4, "CORPUS/ply-empty.ply"},
    {"StlEmpty", "render CORPUS/stl-empty.stl -o OUT/out.png", 4, "CORPUS/stl-empty.stl"},
    {"GlbEmpty", "render CORPUS/glb-empty.glb -o OUT/out.png", 4,
     "CORPUS/glb-empty.glb: empty file: a GLB starts with the magic \"glTF\""},
    {"GlbBadMagicIsNotInvalidJson", "render CORPUS/glb-bad-magic.glb -o OUT/out.png", 4,
     "CORPUS/glb-bad-magic.glb: not a GLB file: it does not start with the magic \"glTF\" (its "
     "first 4 bytes are 7b 22 61 73)"},
    {"StlWithoutEndsolidIsAWarning", "check CORPUS/stl-no-endsolid.stl", 0,
     "warning: CORPUS/stl-no-endsolid.stl:15: no \"endsolid\" line: the file may be cut short "
     "after a facet; 2 facets read"},
    {"ObjIsADirectory", "render CORPUS/obj-directory.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-directory.scene.json:3:30: /objects/0/file: cannot read mesh"},
    {"MtlMissingFileIsAWarning", "check CORPUS/mtl-missing-file.scene.json", 0,
     "warning: CORPUS/mtl-missing-file.obj:1: cannot read material library CORPUS/no-such.mtl"},
    {"MtlBadNumber", "render CORPUS/mtl-bad-numbers.scene.json -o OUT/out.png", 4,
     "CORPUS/bad-numbers.mtl:2:8: malformed number \"abc\""},
    {"MtlMissingTextureIsAWarning", "check CORPUS/mtl-missing-texture.scene.json", 0,
     "warning: CORPUS/missing-texture.mtl:1: cannot read texture CORPUS/no-such-texture.bmp"},
    {"SceneSyntaxError", "render CORPUS/scene-syntax-error.json -o OUT/out.png", 4,
     "CORPUS/scene-syntax-error.json:3:23: invalid JSON"},
    {"SceneNumberOverflow", "render CORPUS/scene-number-overflow.json -o OUT/out.png", 4,
     "CORPUS/scene-number-overflow.json:2:36: invalid JSON: the number 1e400 is out of range"},
    {"SceneWrongType", "render CORPUS/scene-wrong-type.json -o OUT/out.png", 4,
     "CORPUS/scene-wrong-type.json:3:34: /objects/0/radius: has the wrong type"},
    {"SceneUnknownKey", "render CORPUS/scene-unknown-key.json -o OUT/out.png", 4,
     "CORPUS/scene-unknown-key.json:3:3: unknown key \"lightz\""},
    {"SceneOutOfRange", "render CORPUS/scene-out-of-range.json -o OUT/out.png", 4,
     "CORPUS/scene-out-of-range.json:2:27: /camera/fov_y_deg: must be < 180, got 270"},
    {"SceneReferencesItself", "render CORPUS/scene-references-itself.json -o OUT/out.png", 4,
     "/objects/0/file: the mesh file is this scene file itself"},
    {"SceneRoughnessOutOfRange", "render CORPUS/scene-roughness-out-of-range.json -o OUT/out.png",
     4,
     "CORPUS/scene-roughness-out-of-range.json:2:36: /materials/m/roughness: must be > 0, got 0"},
    {"SceneMissingMesh", "render CORPUS/scene-missing-mesh.json -o OUT/out.png", 4,
     "CORPUS/scene-missing-mesh.json:3:30: /objects/0/file: cannot read mesh"},
    // Nesting (docs/scene-format.md, "Limits"): refused before any parser
    // walks it, in little memory, at the bracket past the limit.
    {"SceneNestedTooDeep", "render CORPUS/scene-nested-too-deep.json -o OUT/out.png", 4,
     "CORPUS/scene-nested-too-deep.json:1:262: nested too deep: more than 256 levels of arrays "
     "and objects (SHADEDIFF_MAX_JSON_DEPTH raises the limit)"},
    {"SuiteNestedTooDeep", "suite CORPUS/suite-nested-too-deep.json -o OUT/suite", 4,
     "CORPUS/suite-nested-too-deep.json:1:266: nested too deep: more than 256 levels"},
    {"GltfNestedTooDeep", "render CORPUS/gltf-nested-too-deep.gltf -o OUT/out.png", 4,
     "CORPUS/gltf-nested-too-deep.gltf:1:1571: nested too deep"},
    {"SceneNestingUnderARaisedLimitStillChecked",
     "render CORPUS/scene-nested-too-deep.json -o OUT/out.png", 4,
     "CORPUS/scene-nested-too-deep.json:1:1006: nested too deep: more than 1000 levels",
     "SHADEDIFF_MAX_JSON_DEPTH=1000"},
    {"MalformedJsonDepthLimit", "check sphere-point", 64,
     "SHADEDIFF_MAX_JSON_DEPTH=\"deep\": expected a whole number", "SHADEDIFF_MAX_JSON_DEPTH=deep"},
    {"SceneOverTheTextLimit", "check CORPUS/scene-syntax-error.json", 4,
     "cannot read CORPUS/scene-syntax-error.json: 47 bytes, more than the limit of 16 bytes for a "
     "text input; set SHADEDIFF_MAX_TEXT_BYTES",
     "SHADEDIFF_MAX_TEXT_BYTES=16"},
    // Framing: finite in float, or refused.
    {"PlyTooLargeToFrame", "render CORPUS/ply-huge-coordinates.ply -o OUT/out.png", 4,
     "CORPUS/ply-huge-coordinates.ply: model too large to frame (extent 3e+38 world units, "
     "bounding radius 2.6e+38;"},
    {"PlyAt1e20TooLargeToFrame", "render CORPUS/ply-coordinates-1e20.ply -o OUT/out.png", 4,
     "CORPUS/ply-coordinates-1e20.ply: model too large to frame (extent 1e+20 world units"},
    {"PlyTinyIsFramedWithAWarning", "check CORPUS/ply-tiny-coordinates.ply", 0,
     "warning: CORPUS/ply-tiny-coordinates.ply: a tiny model (extent 1e-08 world units, bounding "
     "radius 8.66e-09): it is framed"},
    // Model files: counts and sizes refused before anything is allocated,
    // numbers printed readably, one warning for one problem.
    {"PlyFaceCountOverTheModelLimit", "render CORPUS/ply-face-count-huge.ply -o OUT/out.png", 4,
     "CORPUS/ply-face-count-huge.ply:7: element face 4000000000: more than the 67108864 faces a "
     "model may have"},
    {"StlCountPastTheEndOfTheFile", "render CORPUS/stl-count-huge.stl -o OUT/out.png", 4,
     "as binary STL its 4294967295 facets need 84 + 50 x 4294967295 = 214748364834 bytes, the "
     "file has 134 (truncated?)"},
    {"PlyHugeIndexPrintedWhole", "render CORPUS/ply-index-huge.ply -o OUT/out.png", 4,
     "CORPUS/ply-index-huge.ply:13: face 0: vertex index 2147483650 out of range (3 vertices)"},
    {"ModelOverTheFileLimit", "render CORPUS/ply-coordinates-1e13.ply -o OUT/out.png", 4,
     "cannot read CORPUS/ply-coordinates-1e13.ply: 189 bytes, more than the limit of 100 bytes "
     "for a model or image file; set SHADEDIFF_MAX_FILE_BYTES",
     "SHADEDIFF_MAX_FILE_BYTES=100"},
    // An ASCII PLY element is one line: a row with a value too many or too
    // few, or rows past the declared counts, reached assimp (which leaks on
    // them: fuzz_model) and shifted every value after.
    {"PlyRowWithAValueTooMany", "check CORPUS/ply-row-too-long.ply", 4,
     "CORPUS/ply-row-too-long.ply:11: vertex 2 starts on the line where the vertex before ends: "
     "a value too many there (an ASCII PLY element is a line of its own)"},
    {"PlyRowWithAValueTooFew", "check CORPUS/ply-row-too-short.ply", 4,
     "CORPUS/ply-row-too-short.ply:11: vertex 1 runs on to line 12: a value too few (an ASCII PLY "
     "element is a line of its own)"},
    {"PlyDataAfterTheLastElement", "check CORPUS/ply-data-after-the-last-element.ply", 4,
     "CORPUS/ply-data-after-the-last-element.ply:14: data after the last element the header "
     "declares"},
    {"PlyDegenerateFaceIsOneWarning", "check CORPUS/ply-degenerate-face.ply", 0,
     "warning: CORPUS/ply-degenerate-face.ply: 1 degenerate (zero-area) triangles ignored for "
     "normals; 1 vertices touch only degenerate triangles, their normal is (0, 1, 0)\n"},
    {"PlyShortFaceIsOneWarning", "check CORPUS/ply-short-face.ply", 0,
     "warning: CORPUS/ply-short-face.ply: 1 faces with fewer than 3 vertices ignored\n", "",
     "point and line primitives"},
    // Lights: the rasterizer takes any count (tests/many_lights_test.cpp);
    // the shader interface's uniform array takes 256.
    {"ValidateMoreLightsThanTheInterface",
     "validate CORPUS/scene-257-lights.json --fragment CORPUS/../../pipeline/shaders/template.frag "
     "--json OUT/v.json",
     4, "CORPUS/scene-257-lights.json: 257 lights: the shader interface takes at most 256"},
    // Options: every value checked before anything is read or rendered.
    {"RunThresholdNan", "run sphere-point --threshold nan -o OUT/run", 64,
     "shadediff: --threshold: expected a number, got nan"},
    {"RunThresholdInfinite", "run sphere-point --threshold inf -o OUT/run", 64,
     "--threshold: must be finite, got inf"},
    {"RunSilhouetteDepthNan", "run sphere-point --silhouette-depth nan -o OUT/run", 64,
     "--silhouette-depth: expected a number, got nan"},
    {"CompareWarnNan", "compare CORPUS/img-8x8.png CORPUS/img-8x8.png --warn nan --json OUT/j.json",
     64, "--warn: expected a number, got nan"},
    {"CompareScaleNotANumber",
     "compare CORPUS/img-8x8.png CORPUS/img-8x8.png -o OUT/d.exr --scale x2 --json OUT/j.json", 64,
     "--scale: expected a number, got \"x2\""},
    {"SweepThresholdNegative", "sweep sphere-point --threshold -1 -o OUT/sweep", 64,
     "--threshold: must be >0, got -1"},
    {"ShadingByNumber", "render sphere-point --shading 3 -o OUT/out.png", 64,
     "shadediff: --shading: \"3\" is not one of flat, gouraud, phong, exact"},
    {"ShadingUnknownName", "render sphere-point --shading nope -o OUT/out.png", 64,
     "shadediff: --shading: \"nope\" is not one of flat, gouraud, phong, exact"},
    {"RunModesByNumber", "run sphere-point --modes flat,1 -o OUT/run", 64,
     "--modes: \"1\" is not one of flat, gouraud, phong"},
    {"UnknownOptionHasThePrefix", "render sphere-point --no-such-option -o OUT/out.png", 64,
     "shadediff: The following argument was not expected: --no-such-option"},
    {"SizeOptionOverTheMemoryLimit", "render sphere-point --size 4096x4096 -o OUT/out.png", 64,
     "--size 4096x4096: a 4096 x 4096 image needs about 3.91 GiB (250 bytes a pixel, either "
     "renderer), more than the limit of 1 GiB; set SHADEDIFF_MAX_MEMORY",
     "SHADEDIFF_MAX_MEMORY=1G"},
    {"RunSizeOptionOverTheMemoryLimit", "run sphere-point --size 4096x4096 -o OUT/run", 64,
     "--size 4096x4096: a 4096 x 4096 image needs about 3.91 GiB", "SHADEDIFF_MAX_MEMORY=1G"},
    // Resource limits (docs/scene-format.md, "Limits").
    {"ImageOverThePixelLimit", "render CORPUS/scene-image-too-large.json -o OUT/out.png", 4,
     "CORPUS/scene-image-too-large.json:2:22: /image/width: 20000 x 20000 = 400000000 pixels is "
     "more than the limit of 268435456 pixels (16384 x 16384); set SHADEDIFF_MAX_IMAGE_PIXELS to "
     "raise it"},
    {"ImageRaisedPixelLimitStillNeedsMemory",
     "render CORPUS/scene-image-too-large.json -o OUT/out.png", 4,
     "CORPUS/scene-image-too-large.json:2:22: /image/width: a 20000 x 20000 image needs about "
     "93.1 GiB (250 bytes a pixel, either renderer), more than the limit of 16 GiB; set "
     "SHADEDIFF_MAX_MEMORY",
     "SHADEDIFF_MAX_IMAGE_PIXELS=400000000 SHADEDIFF_MAX_MEMORY=16G"},
    {"SizeOptionOverThePixelLimit", "render sphere-point --size 20000x20000 -o OUT/out.png", 64,
     "--size 20000x20000: 400000000 pixels is more than the limit of 268435456 pixels (16384 x "
     "16384); set SHADEDIFF_MAX_IMAGE_PIXELS to raise it"},
    {"SizeOptionUnderALoweredPixelLimit",
     "render CORPUS/obj-over-memory-limit.scene.json --size 64x64 -o OUT/out.png", 64,
     "--size 64x64: 4096 pixels is more than the limit of 1000 pixels;",
     "SHADEDIFF_MAX_IMAGE_PIXELS=1000"},
    {"SceneImageUnderALoweredPixelLimit", "render sphere-point -o OUT/out.png", 4,
     "builtin:sphere-point.json:5:22: /image/width: 384 x 384 = 147456 pixels is more than the "
     "limit of 1000 pixels; set SHADEDIFF_MAX_IMAGE_PIXELS to raise it",
     "SHADEDIFF_MAX_IMAGE_PIXELS=1000"},
    {"MalformedMemoryLimit", "check sphere-point", 64,
     "SHADEDIFF_MAX_MEMORY=\"lots\": expected a whole number of bytes",
     "SHADEDIFF_MAX_MEMORY=lots"},
    {"TrianglesOverThePerObjectCap", "render CORPUS/scene-too-many-triangles.json -o OUT/out.png",
     4,
     "CORPUS/scene-too-many-triangles.json:3:15: /objects/0: object would have 8589803520 "
     "triangles (limit 67108864)"},
    {"TrianglesOverTheMemoryLimit", "render CORPUS/scene-over-memory-limit.json -o OUT/out.png", 4,
     "CORPUS/scene-over-memory-limit.json:3:15: /objects/0: this object's 67092480 triangles would "
     "bring the scene to 67092480 triangles and about 12.5 GiB (200 bytes a triangle and 250 a "
     "pixel, either renderer), more than the limit of 1 GiB; set SHADEDIFF_MAX_MEMORY",
     "SHADEDIFF_MAX_MEMORY=1G"},
    {"ObjOverTheMemoryLimit", "render CORPUS/obj-over-memory-limit.scene.json -o OUT/out.png", 4,
     "CORPUS/obj-over-memory-limit.scene.json:3:40: /objects/0/file: this object's 32 "
     "triangles would bring the scene to 32 triangles and about 12.7 KiB (400 bytes a triangle "
     "and 250 a pixel, either renderer), more than the limit of 9.77 KiB; set "
     "SHADEDIFF_MAX_MEMORY (bytes, e.g. 64G) to change the limit, or use a smaller mesh",
     "SHADEDIFF_MAX_MEMORY=10000"},
    {"CompareTruncatedPng",
     "compare CORPUS/img-8x8.png CORPUS/img-truncated.png --json OUT/j.json --heatmap OUT/h.png", 4,
     "cannot read CORPUS/img-truncated.png"},
    {"CompareTruncatedExr",
     "compare CORPUS/img-truncated.exr CORPUS/img-8x8.png --json OUT/j.json --heatmap OUT/h.png", 4,
     "cannot read CORPUS/img-truncated.exr"},
    {"CompareExrAttributePastTheEnd",
     "compare CORPUS/img-attribute-past-end.exr CORPUS/img-8x8.png --json OUT/j.json", 4,
     "cannot read CORPUS/img-attribute-past-end.exr: truncated EXR: attribute \"Software\" "
     "(string) at byte 159 declares 1191182460 bytes, the file ends at byte 431"},
    {"CompareExrChannelListPastItsSize",
     "compare CORPUS/img-chlist-past-its-size.exr CORPUS/img-8x8.png --json OUT/j.json", 4,
     "cannot read CORPUS/img-chlist-past-its-size.exr: malformed EXR: attribute \"channels\" "
     "(chlist) at byte 66 declares 206 bytes, its value takes more"},
    {"CompareZeroSize",
     "compare CORPUS/img-8x8.png CORPUS/img-zero-size.png --json OUT/j.json --heatmap OUT/h.png", 4,
     "cannot read CORPUS/img-zero-size.png"},
    {"CompareNotAnImage",
     "compare CORPUS/img-8x8.png CORPUS/img-not-an-image.png --json OUT/j.json", 4,
     "cannot read CORPUS/img-not-an-image.png"},
    {"CompareSizesDiffer",
     "compare CORPUS/img-8x8.png CORPUS/img-8x9.png --json OUT/j.json --heatmap OUT/h.png", 3,
     "compare: image sizes differ: reference 8x8, test 8x9"},
    {"ValidateShaderDoesNotCompile",
     "validate sphere-point --fragment CORPUS/shader-does-not-compile.frag --json OUT/v.json", 4,
     "CORPUS/shader-does-not-compile.frag:4:"},
    {"ValidateShaderRedeclaresOutput",
     "validate sphere-point --fragment CORPUS/shader-redeclares-output.frag --json OUT/v.json", 4,
     "CORPUS/shader-redeclares-output.frag:2:"},
    {"ValidateShaderLinkMismatch",
     "validate sphere-point --vertex CORPUS/shader-link-mismatch.vert --fragment "
     "CORPUS/shader-link-mismatch.frag --json OUT/v.json",
     4, "shader program does not link"},
    {"ValidateShaderMissing",
     "validate sphere-point --fragment CORPUS/no-such-shader.frag --json OUT/v.json", 4,
     "cannot read CORPUS/no-such-shader.frag"},
    {"ValidateReflectionNotInTheInterface",
     "validate reflection-models --fragment CORPUS/shader-does-not-compile.frag", 64,
     "the shader interface has phong and blinn-phong"},
    // Suite manifests (docs/suite.md): nothing runs, no output folder is made.
    {"SuiteUnknownKey", "suite CORPUS/suite-unknown-key.json -o OUT/suite", 4,
     "CORPUS/suite-unknown-key.json:3:46: unknown key \"shadng\" in /cases/0"},
    {"SuiteDuplicateName", "suite CORPUS/suite-duplicate-name.json -o OUT/suite", 4,
     "CORPUS/suite-duplicate-name.json:6:14: duplicate case name \"same\" (first at line 5)"},
    {"SuiteTruncated", "suite CORPUS/suite-truncated.json -o OUT/suite", 4,
     "CORPUS/suite-truncated.json:4:1: invalid JSON"},
    {"SuiteUnknownScene", "suite CORPUS/suite-unknown-scene.json -o OUT/suite", 4,
     "CORPUS/suite-unknown-scene.json:3:36: no scene file CORPUS/no-such-scene.json and no "
     "built-in scene \"no-such-scene.json\""},
    {"SuiteBadEnumInAList", "suite CORPUS/suite-bad-enum.json -o OUT/suite", 4,
     "CORPUS/suite-bad-enum.json:3:66: /cases/0/shading/1: \"wireframe\" is not one of \"flat\", "
     "\"gouraud\", \"phong\", \"exact\""},
    {"SuiteMergeNotASuite", "suite merge CORPUS -o OUT/merged", 4, "suite.json"},
    {"CompareMaskTruncated",
     "compare CORPUS/img-8x8.png CORPUS/img-8x8.png --mask CORPUS/img-truncated.png --json "
     "OUT/j.json",
     4, "cannot read CORPUS/img-truncated.png"},
    {"CompareMaskSizeDiffers",
     "compare CORPUS/img-8x8.png CORPUS/img-8x8.png --mask CORPUS/img-8x9.png --json OUT/j.json", 3,
     "compare: mask CORPUS/img-8x9.png is 8x9, the images are 8x8"},
    {"CompareUnknownChannel",
     "compare CORPUS/img-8x8.png CORPUS/img-8x8.png --channels RGBZ --json OUT/j.json", 64,
     "compare: --channels RGBZ: unknown channel 'Z' (use R, G, B, A)"},
    {"CompareDiffUnknownFormat",
     "compare CORPUS/img-8x8.png CORPUS/img-8x8.png --diff OUT/d.xyz --json OUT/j.json", 64,
     "d.xyz: unknown image format \".xyz\" (use .exr)"},
    {"RenderUnknownOutputFormat", "render sphere-point -o OUT/x.tga", 64,
     "x.tga: unknown image format \".tga\" (use .exr, .png, .tif, .tiff, .hdr, .bmp, .jpg, .jpeg; "
     ".exr keeps the AOVs)"},
    {"RenderNoOutputExtension", "render sphere-point -o OUT/x", 64, "x: no file extension"},
    {"SceneShowUnknown", "scene show no-such-scene", 4,
     "scene show: no built-in scene \"no-such-scene\" (shadediff scenes lists them)"},
    {"CompareSecondTestSizeDiffers",
     "compare CORPUS/img-8x8.png CORPUS/img-8x8.png CORPUS/img-8x9.png --json OUT/j.json", 3,
     "compare: image sizes differ: reference 8x8, test 8x9"},
};

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
    return s;
}

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

class Corpus : public testing::TestWithParam<BadInput> {};

TEST_P(Corpus, AnsweredClearlyWithNothingWritten) {
    const BadInput& c = GetParam();
    const std::string corpus = std::string(SHADEDIFF_SOURCE_DIR) + "/tests/corpus";
    const fs::path out =
        fs::temp_directory_path() / ("shadediff_corpus_" + std::to_string(getpid()));
    fs::remove_all(out);
    fs::create_directories(out);
    std::string args = replaceAll(replaceAll(c.args, "CORPUS", corpus), "OUT", out.string());
    const auto start = std::chrono::steady_clock::now();
    const std::string env = *c.env ? "env " + std::string(c.env) + " " : "";
    FILE* p =
        popen((env + "timeout 10 " + std::string(SHADEDIFF_CLI) + " " + args + " 2>&1 >/dev/null")
                  .c_str(),
              "r");
    std::string err;
    std::array<char, 4096> buf;
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) err.append(buf.data(), n);
    const int status = pclose(p);
    const double seconds = shadediff::secondsSince(start);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal";
    const int code = WEXITSTATUS(status);
    EXPECT_NE(code, 124) << "timed out";
    EXPECT_LT(code, 128) << "a signal (exit " << code << ")";
    EXPECT_EQ(code, c.exitCode) << err;
    EXPECT_LT(seconds, 10.0);
    EXPECT_NE(err.find(replaceAll(c.message, "CORPUS", corpus)), std::string::npos) << err;
    if (*c.absent) {
        EXPECT_EQ(err.find(c.absent), std::string::npos) << err;
    }
    // Peak memory: the largest resident set of any command run so far
    // (RUSAGE_CHILDREN keeps the maximum over every child waited for).
    struct rusage usage {};
    getrusage(RUSAGE_CHILDREN, &usage);
    EXPECT_LT(usage.ru_maxrss, 2L << 20) << "KiB: over 2 GiB peak resident memory";
    if (c.exitCode != 0) {
        // Our message is the last line (libpng prints its own "libpng error:"
        // line to stderr first when OIIO reads a truncated PNG; OIIO gives no way
        // to silence it).
        std::string last = err.substr(0, err.find_last_not_of('\n') + 1);
        last = last.substr(last.rfind('\n') == std::string::npos ? 0 : last.rfind('\n') + 1);
        EXPECT_EQ(last.rfind("shadediff: ", 0), 0u) << err;
        // Nothing written: no output, no temporary.
        for (const auto& e : fs::directory_iterator(out)) ADD_FAILURE() << "left " << e.path();
    }
    fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(BadInputs, Corpus, testing::ValuesIn(kCorpus),
                         [](const testing::TestParamInfo<BadInput>& info) {
                             return std::string(info.param.name);
                         });

// What a command writes to stdout alone, and its exit status.
std::pair<int, std::string> stdoutOf(const std::string& args) {
    FILE* p = popen(
        ("timeout 10 " + std::string(SHADEDIFF_CLI) + " " + args + " 2>/dev/null").c_str(), "r");
    std::string out;
    std::array<char, 4096> buf;
    while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// A scene path that is a link to /dev/zero (a device: no size to check
// first) is read up to the text limit, then refused.
TEST(BadInputs, ASceneThatIsALinkToDevZeroEnds) {
    const fs::path out = fs::temp_directory_path() / ("shadediff_zero_" + std::to_string(getpid()));
    fs::remove_all(out);
    fs::create_directories(out);
    fs::create_symlink("/dev/zero", out / "scene.json");
    for (const char* env : {"", "env SHADEDIFF_MAX_TEXT_BYTES=1M "}) {
        FILE* p = popen((std::string(env) + "timeout 10 " + SHADEDIFF_CLI + " check " +
                         (out / "scene.json").string() + " 2>&1 >/dev/null")
                            .c_str(),
                        "r");
        std::string err;
        std::array<char, 4096> buf;
        while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) err.append(buf.data(), n);
        const int status = pclose(p);
        ASSERT_TRUE(WIFEXITED(status)) << env;
        EXPECT_EQ(WEXITSTATUS(status), 4) << env << err;
        EXPECT_NE(err.find("scene.json: more than the limit of " +
                           std::string(*env ? "1 MiB" : "64 MiB") +
                           " for a text input; set SHADEDIFF_MAX_TEXT_BYTES"),
                  std::string::npos)
            << err;
    }
    fs::remove_all(out);
}

// With --json -, standard output is the JSON document alone (the summary
// goes to stderr): it parses whole.
TEST(BadInputs, JsonToStdoutIsTheJsonAlone) {
    const std::string corpus = std::string(SHADEDIFF_SOURCE_DIR) + "/tests/corpus";
    for (const std::string& args :
         {"compare " + corpus + "/img-8x8.png " + corpus + "/img-8x8.png --json -",
          "compare " + corpus + "/img-8x8.png " + corpus + "/img-8x8.png " + corpus +
              "/img-8x8.png --json /dev/stdout",
          std::string("stability --json -")}) {
        const auto [code, out] = stdoutOf(args);
        EXPECT_EQ(code, 0) << args;
        const nlohmann::json j = nlohmann::json::parse(out, nullptr, /*allow_exceptions=*/false);
        EXPECT_FALSE(j.is_discarded()) << args << "\n" << out;
    }
}

// Bounds are printed short: DBL_MAX (an option without an upper bound) as
// ">=0", never its 309 digits, in every command's help and in the errors.
TEST(BadInputs, HelpAndBoundsPrintNoLongNumbers) {
    const std::regex longNumber("[0-9]{16,}");
    for (const char* args :
         {"render --help", "run --help", "sweep --help", "compare --help", "suite --help",
          "stability --help", "validate --help", "run sphere-point --threshold -1 -o /nonexistent",
          "compare a.png b.png --warn -1"}) {
        FILE* p =
            popen(("timeout 10 " + std::string(SHADEDIFF_CLI) + " " + args + " 2>&1").c_str(), "r");
        std::string out;
        std::array<char, 4096> buf;
        while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
        pclose(p);
        EXPECT_FALSE(std::regex_search(out, longNumber)) << args << "\n" << out;
    }
}

TEST(BadInputs, AFailedRenderKeepsTheFileItWouldHaveReplaced) {
    const fs::path out = fs::temp_directory_path() / ("shadediff_keep_" + std::to_string(getpid()));
    fs::create_directories(out);
    const fs::path keep = out / "keep.png";
    std::ofstream(keep) << "previous contents";
    const std::string cmd = std::string(SHADEDIFF_CLI) + " render " + SHADEDIFF_SOURCE_DIR +
                            "/tests/corpus/obj-nan-coordinate.scene.json -o " + keep.string() +
                            " 2>/dev/null";
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 4);
    std::ifstream in(keep);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(text, "previous contents");
    fs::remove_all(out);
}

}  // namespace
