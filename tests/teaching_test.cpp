// The teaching scenes: every built-in scene that carries a lesson is run
// through the main job (pipeline::run and its report, in process; or
// `shadediff render`) at a small size, and the fact its
// description teaches is asserted with a margin. Each margin was measured on
// llvmpipe (Mesa 22.3, Debian 12) at the sizes used here; the comment beside
// it gives the measured value, so a change that weakens a lesson fails here.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/run.h"
#include "report/run_report.h"
#include "src/image/frame.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"
#include "tests/shell.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using shadediff::Frame;
using shadediff::testing_support::shell;

const std::string kCli = SHADEDIFF_CLI;

// A folder per test, removed at the end.
class Teaching : public testing::Test {
protected:
    void SetUp() override {
        const auto* info = testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("shadediff_teaching_" + std::string(info->name()) + "_" + std::to_string(getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // The main job on the built-in SCENE at SIZE ("WxH") into DIR/SCENE, as
    // `shadediff run` does it; returns run.json. Skips the test when the
    // machine has no GL context ("cannot create").
    json run(const std::string& scene, const std::string& size) {
        const fs::path out = dir_ / scene;
        shadediff::pipeline::RunOptions o;
        o.dir = out.string();
        std::sscanf(size.c_str(), "%dx%d", &o.width, &o.height);
        try {
            const shadediff::pipeline::RunResult r =
                shadediff::pipeline::run(shadediff::loadScene("builtin:" + scene + ".json"), o);
            shadediff::report::writeRunReport(r, o.dir, "teaching test");
        } catch (const shadediff::Error& e) {
            if (std::string(e.what()).find("cannot create") != std::string::npos) {
                skipped_ = true;
                return {};
            }
            ADD_FAILURE() << e.what();
            return {};
        }
        return json::parse(std::ifstream(out / "run.json"));
    }
    Frame frame(const std::string& scene, const std::string& stem) const {
        return shadediff::readFrame((dir_ / scene / (stem + ".exr")).string());
    }

    fs::path dir_;
    bool skipped_ = false;
};

#define RUN_OR_SKIP(var, scene, size)                              \
    const json var = run(scene, size);                             \
    if (skipped_) GTEST_SKIP() << "no GL context on this machine"; \
    ASSERT_TRUE(var.is_object())

// The comparison of raster MODE against the reference in run.json.
const json& vsReference(const json& run, const std::string& mode) {
    for (const json& m : run["modes"])
        if (m["mode"] == mode) return m["vs_reference"];
    ADD_FAILURE() << "no mode " << mode;
    static const json none;
    return none;
}

// The statistics of the object called NAME in a comparison's per-object list.
const json& objectStats(const json& comparison, const std::string& name) {
    for (const json& o : comparison["objects"])
        if (o["name"] == name) return o["stats"];
    ADD_FAILURE() << "no object " << name;
    static const json none;
    return none;
}

double luminance(const glm::vec4& c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }
double pixelError(const glm::vec4& a, const glm::vec4& b) {
    return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

// gouraud-highlight: the quad's four vertices are all far from the light, so
// Gouraud's colour at the quad's centre is an interpolation of four dim
// corners and misses the diffuse peak and highlight that Phong shading finds.
TEST_F(Teaching, GouraudHighlightIsLostAtTheQuadCentre) {
    RUN_OR_SKIP(r, "gouraud-highlight", "96x96");
    const Frame ref = frame("gouraud-highlight", "reference");
    const Frame gouraud = frame("gouraud-highlight", "raster-gouraud");
    const Frame phong = frame("gouraud-highlight", "raster-phong");
    // The camera looks at the quad's centre, the origin: the middle of the image.
    const int x = 48, y = 48;
    const double eGouraud = pixelError(gouraud.at(x, y), ref.at(x, y));
    const double ePhong = pixelError(phong.at(x, y), ref.at(x, y));
    // Measured: the reference is 1.10 (luminance) there, Gouraud 0.028, an
    // error of 1.43; Phong's error is 4.8e-7 (the quad is flat, so per-pixel
    // shading is the exact model up to float rounding).
    EXPECT_GT(eGouraud, 1.0);
    EXPECT_LT(luminance(gouraud.at(x, y)), 0.1 * luminance(ref.at(x, y)));
    EXPECT_LT(ePhong, 1e-4);
    // Over the whole interior mask: 1.86 against 1.3e-5.
    const double iG = vsReference(r, "gouraud")["regions"]["interior"]["max"]["value"];
    const double iP = vsReference(r, "phong")["regions"]["interior"]["max"]["value"];
    EXPECT_GT(iG, 1e4 * iP);
}

// spot-plane: the cone (radius 1.4 on the floor, full intensity inside 0.97)
// is about one 1.5-unit cell of the 4x4 plane. Gouraud sees it only at the
// vertices: its bright core is lost and what the vertices do see is smeared
// over their whole cells, outside the cone.
TEST_F(Teaching, SpotPlaneGouraudLosesTheCoreAndSmearsTheCone) {
    RUN_OR_SKIP(r, "spot-plane", "128x128");
    const Frame ref = frame("spot-plane", "reference");
    double peak = 0;
    for (const glm::vec4& c : ref.rgba) peak = std::max(peak, luminance(c));
    struct Counts {
        std::size_t core = 0;   // pixels at >= 90% of the reference's peak luminance
        std::size_t spill = 0;  // pixels over 10% of the peak where the reference is < 5%
    };
    auto count = [&](const Frame& f) {
        Counts n;
        for (std::size_t p = 0; p < f.pixelCount(); ++p) {
            const double c = luminance(f.rgba[p]);
            n.core += c >= 0.9 * peak;
            n.spill += luminance(ref.rgba[p]) < 0.05 * peak && c > 0.1 * peak;
        }
        return n;
    };
    const Counts cr = count(ref), cg = count(frame("spot-plane", "raster-gouraud")),
                 cp = count(frame("spot-plane", "raster-phong"));
    // Measured: core 551 pixels in the reference and in Phong, 6 in Gouraud;
    // spill 0 in the reference and in Phong, 788 in Gouraud.
    EXPECT_GT(cr.core, 400u);
    EXPECT_EQ(cp.core, cr.core);
    EXPECT_LT(cg.core, cr.core / 10);
    EXPECT_EQ(cp.spill, 0u);
    EXPECT_GT(cg.spill, 400u);
    // The plane is flat: Phong is exact to float noise (5.8e-6); Gouraud's
    // interior error reaches 0.86.
    EXPECT_LT(vsReference(r, "phong")["regions"]["interior"]["max"]["value"].get<double>(), 1e-4);
    EXPECT_GT(vsReference(r, "gouraud")["regions"]["interior"]["max"]["value"].get<double>(), 0.5);
}

// tessellation-series: four spheres of 6, 10, 16 and 32 segments against the
// analytic sphere. Per object (every pixel the reference gives to that
// sphere: silhouette and shading together) the RMS error falls with the
// segments in every mode, and Phong stays below Gouraud.
TEST_F(Teaching, TessellationSeriesErrorFallsWithSegments) {
    RUN_OR_SKIP(r, "tessellation-series", "256x80");
    const char* spheres[] = {"segments-6", "segments-10", "segments-16", "segments-32"};
    std::map<std::string, std::vector<double>> rms;
    for (const char* m : {"flat", "gouraud", "phong"})
        for (const char* o : spheres)
            rms[m].push_back(objectStats(vsReference(r, m), o)["rms"].get<double>());
    // Measured RMS, 6 -> 10 -> 16 -> 32 segments:
    //   flat    0.171  0.131  0.074  0.030
    //   gouraud 0.163  0.129  0.062  0.021
    //   phong   0.110  0.055  0.024  0.0060
    // The smallest step is flat's and gouraud's first (x1.27 to x1.31): each
    // step must fall by at least 15%.
    for (const auto& [m, e] : rms)
        for (std::size_t i = 1; i < e.size(); ++i)
            EXPECT_LT(e[i], e[i - 1] / 1.15) << m << " " << spheres[i];
    // Phong below Gouraud on every sphere (measured x1.48 at 6 segments, x3.5 at 32).
    for (std::size_t i = 0; i < 4; ++i)
        EXPECT_LT(rms["phong"][i], rms["gouraud"][i] / 1.25) << spheres[i];
}

// flat-cylinder: one colour per facet. The reference is the exact cylinder
// (the quadric side): flat's error is all faceting, Phong's on the same 12
// facets is the small error of their interpolated normals.
TEST_F(Teaching, FlatCylinderHasOneColourPerFacet) {
    RUN_OR_SKIP(r, "flat-cylinder", "96x96");
    const double flat = vsReference(r, "flat")["regions"]["interior"]["mean"];
    const double gouraud = vsReference(r, "gouraud")["regions"]["interior"]["mean"];
    const double phong = vsReference(r, "phong")["regions"]["interior"]["mean"];
    // Measured interior mean error (2026-12-15, exact cylinder): flat 0.052,
    // gouraud 0.022, phong 2.1e-3 (before the exact cylinder phong was its
    // own reference, 3.6e-8).
    EXPECT_GT(flat, 0.03);
    EXPECT_GT(flat, 1.5 * gouraud);
    EXPECT_GT(phong, 5e-4);  // not compared with itself any more
    EXPECT_LT(phong, flat / 10);
    // Within each triangle the flat raster is one colour (measured range 0),
    // while the reference varies by up to 0.49 in luminance inside a triangle.
    auto widestRangeInATriangle = [](const Frame& f) {
        std::map<std::uint32_t, std::pair<double, double>> range;
        for (std::size_t p = 0; p < f.pixelCount(); ++p) {
            if (f.objectId[p] == shadediff::kNoHit) continue;
            const double y = luminance(f.rgba[p]);
            auto [it, fresh] = range.try_emplace(f.primitiveId[p], y, y);
            it->second.first = std::min(it->second.first, y);
            it->second.second = std::max(it->second.second, y);
        }
        double widest = 0;
        for (const auto& [id, mm] : range) widest = std::max(widest, mm.second - mm.first);
        return widest;
    };
    EXPECT_LT(widestRangeInATriangle(frame("flat-cylinder", "raster-flat")), 1e-6);
    EXPECT_GT(widestRangeInATriangle(frame("flat-cylinder", "reference")), 0.2);
}

// falloff: the disk centre on each tile is straight in front of its light
// (N.L = 1, distance d), so its value is kd * Id * a(d) with kd = 0.8 and
// Id * a(1) = 1 for every form: 0.8 / (kc + kl d + kq d^2) * (kc + kl + kq).
TEST_F(Teaching, FalloffFormsDimAsTheirFormulaSays) {
    RUN_OR_SKIP(r, "falloff", "192x144");
    const Frame ref = frame("falloff", "reference");
    std::map<std::uint32_t, double> peak;  // by object id: the brightest pixel of each tile
    for (std::size_t p = 0; p < ref.pixelCount(); ++p)
        if (ref.objectId[p] != shadediff::kNoHit)
            peak[ref.objectId[p]] = std::max(peak[ref.objectId[p]], luminance(ref.rgba[p]));
    const double forms[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0.35, 0.44}};
    const double distances[3] = {1, 2, 4};
    ASSERT_EQ(peak.size(), 12u);
    for (int f = 0; f < 4; ++f)
        for (int i = 0; i < 3; ++i) {
            const double* k = forms[f];
            const double d = distances[i];
            const double expected = 0.8 * (k[0] + k[1] + k[2]) / (k[0] + k[1] * d + k[2] * d * d);
            // Measured: within 0.1% (the worst, 0.7993 for 0.8, is the
            // nearest pixel centre 0.02 units off the disk centre).
            EXPECT_NEAR(peak[std::uint32_t(3 * f + i)], expected, 0.01 * expected)
                << "form " << f << " at d = " << d;
        }
    // At d = 4 the inverse square is the dimmest (0.05), the mixed form next
    // (0.152), then linear (0.2) and constant (0.8).
    EXPECT_LT(peak[8], peak[11]);
    EXPECT_LT(peak[11], peak[5]);
    EXPECT_LT(peak[5], peak[2]);
}

// phong-vs-blinn-phong (Phong, ns 16) against blinn-phong-4n (Blinn-Phong,
// ns 64), the same scene otherwise, both ray traced exactly. With a the
// angle between N and H: when N, L and V lie in one plane the angle between
// R and V is 2a, and ln cos(2a)^n = -2n a^2 - (4/3) n a^4 + ..., while
// ln cos(a)^4n = -2n a^2 - (1/3) n a^4 + ...: the lobes agree up to n a^4.
// The tile, facing the camera with its light beside the camera, is that
// case; on the floor, lit from its far end along the surface (grazing), L
// and V are far apart and the highlight is off their plane: they part.
TEST_F(Teaching, PhongNAndBlinnPhong4nAgreeFacingAndPartAtGrazing) {
    for (const char* s : {"phong-vs-blinn-phong", "blinn-phong-4n"}) {
        const auto rr = shell(kCli + " render " + s + " --shading exact --size 160x160 -o " +
                              (dir_ / (std::string(s) + ".exr")).string());
        ASSERT_EQ(rr.code, 0) << rr.out;
    }
    const auto c =
        shell(kCli + " compare " + (dir_ / "phong-vs-blinn-phong.exr").string() + " " +
              (dir_ / "blinn-phong-4n.exr").string() + " --json " + (dir_ / "c.json").string());
    ASSERT_EQ(c.code, 2) << c.out;  // they differ: "fail" at the default threshold
    const json j = json::parse(std::ifstream(dir_ / "c.json"));
    std::map<int, json> byId;  // object 0 the tile, 1 the floor
    for (const json& o : j["objects"])
        if (o["object_id"].is_number()) byId[o["object_id"].get<int>()] = o["stats"];
    ASSERT_EQ(byId.size(), 2u);
    const Frame phong = shadediff::readFrame((dir_ / "phong-vs-blinn-phong.exr").string());
    double tilePeak = 0;
    for (std::size_t p = 0; p < phong.pixelCount(); ++p)
        if (phong.objectId[p] == 0) tilePeak = std::max(tilePeak, double(phong.rgba[p].b));
    const double tileMax = byId[0]["max"]["value"], floorMax = byId[1]["max"]["value"];
    const double tileRms = byId[0]["rms"], floorRms = byId[1]["rms"];
    // Measured: tile max difference 0.0074 against a tile peak of 0.83 (blue channel; 0.9%),
    // RMS 0.0030; floor max 4.0, RMS 0.18.
    EXPECT_LT(tileMax, 0.02 * tilePeak);
    EXPECT_GT(floorMax, 1.0);
    EXPECT_GT(floorMax, 100 * tileMax);
    EXPECT_GT(floorRms, 20 * tileRms);
}

// teapot-directional / -point / -spot: one teapot and table, one light each.
// The table is a plane: under the directional light its diffuse term is the
// same everywhere (and the light's mirror direction leads away from the
// camera, so it has no highlight), so Gouraud is exact on it; the point
// light's distance and direction vary across each big cell; the spot's
// hard cone edge cuts through cells. The teapot's own Gouraud error stays.
TEST_F(Teaching, TeapotTableGouraudErrorByLightType) {
    std::map<std::string, json> table, pot;
    for (const char* s : {"teapot-directional", "teapot-point", "teapot-spot"}) {
        RUN_OR_SKIP(r, s, "160x120");
        table[s] = objectStats(vsReference(r, "gouraud"), "table");
        pot[s] = objectStats(vsReference(r, "gouraud"), "teapot");
    }
    // Measured table RMS: directional 2.2e-6 (float noise), point 0.022,
    // spot 0.035; table max: point 0.10, spot 0.31.
    EXPECT_LT(table["teapot-directional"]["rms"].get<double>(), 1e-4);
    EXPECT_GT(table["teapot-point"]["rms"].get<double>(), 0.01);
    EXPECT_GT(table["teapot-spot"]["rms"].get<double>(),
              1.3 * table["teapot-point"]["rms"].get<double>());
    EXPECT_GT(table["teapot-spot"]["max"]["value"].get<double>(),
              2 * table["teapot-point"]["max"]["value"].get<double>());
    // Measured teapot RMS: 0.047, 0.052, 0.061: Gouraud's highlights on the
    // curved body are wrong under every light type.
    for (const auto& [s, st] : pot) EXPECT_GT(st["rms"].get<double>(), 0.03) << s;
}

// sphere-point: the analytic sphere against its 32x16 tessellation. Under
// Phong shading what is left is the silhouette (the coverage mask: the
// polygon against the circle); on the flat floor Phong is exact and Gouraud
// is not (the inverse-square falloff is not linear across a cell).
TEST_F(Teaching, SpherePointPhongErrorIsTheSilhouette) {
    RUN_OR_SKIP(r, "sphere-point", "128x128");
    const json& masks = vsReference(r, "phong")["regions"];
    const double coverage = masks["coverage"]["mean"], interior = masks["interior"]["mean"];
    const double floorG = objectStats(vsReference(r, "gouraud"), "floor")["rms"];
    const double floorP = objectStats(vsReference(r, "phong"), "floor")["rms"];
    // Measured: coverage-mask mean error 0.155 against 2.6e-4 in the interior
    // (x590); floor RMS Gouraud 0.0027, Phong 4.1e-8.
    EXPECT_GT(coverage, 100 * interior);
    EXPECT_LT(floorP, 1e-5);
    EXPECT_GT(floorG, 100 * floorP);
}

// cornell-box: the point light hangs 0.29 m under the ceiling lamp (a
// two-triangle quad 1.3 x 1.05 m) and the ceiling (two triangles, 5.6 m
// across). Per pixel the lamp right above the light is the brightest thing
// in the picture; Gouraud only sees the corners, 0.88 m and more away.
TEST_F(Teaching, CornellBoxCeilingHotSpotIsLostByGouraud) {
    RUN_OR_SKIP(r, "cornell-box", "96x96");
    const Frame ref = frame("cornell-box", "reference");
    std::size_t brightest = 0;
    for (std::size_t p = 0; p < ref.pixelCount(); ++p)
        if (luminance(ref.rgba[p]) > luminance(ref.rgba[brightest])) brightest = p;
    const double yRef = luminance(ref.rgba[brightest]);
    const double yGouraud = luminance(frame("cornell-box", "raster-gouraud").rgba[brightest]);
    const double yPhong = luminance(frame("cornell-box", "raster-phong").rgba[brightest]);
    // Measured at 96x96: the reference's brightest pixel, on the lamp, is 73.2
    // (luminance), Gouraud 2.8 there (3.8%), Phong 73.2 (to 4e-6 relative).
    EXPECT_GT(yRef, 20.0);
    EXPECT_LT(yGouraud, 0.1 * yRef);
    EXPECT_NEAR(yPhong, yRef, 1e-4 * yRef);
}

}  // namespace

namespace {

// earth: the lecture's EarthMaterial (map_Kd ColorMap.bmp, d 0.5) on a sphere
// before a checkered wall. The texture is the same in both renderers, the
// globe shows what is behind it, and compare names the differences under it.
TEST_F(Teaching, EarthIsTexturedHalfTransparentAndAttributedToTransparency) {
    RUN_OR_SKIP(r, "earth", "128x96");
    for (const json& m : r["modes"]) {
        // Rasterizer against its ray-traced twin: the same texels, blended in
        // the same order (a convex globe): measured 7.1e-6 to 7.5e-6.
        EXPECT_LT(m["vs_twin"]["regions"]["interior"]["max"]["value"].get<double>(), 1e-4)
            << m["mode"];
        // Against the reference, differences under the globe are named
        // transparency: measured 2489 (flat), 1050 (gouraud), 295 (phong) pixels.
        EXPECT_GT(m["vs_reference"]["attribution"]["transparency"].get<double>(), 100) << m["mode"];
    }
    // Phong on the flat wall is the exact model: no interior shading
    // difference outside the globe (measured 0 pixels).
    EXPECT_EQ(vsReference(r, "phong")["attribution"]["interpolation"], 0);
    // The texture is there: the globe has oceans (blue over green) and land
    // (green over blue), and the half-transparent globe lets the wall's dark
    // and light squares through (its luminance spans a wide range).
    const Frame ref = frame("earth", "reference");
    std::size_t ocean = 0, land = 0;
    double lo = 1e9, hi = 0;
    for (std::size_t i = 0; i < ref.rgba.size(); ++i) {
        if (ref.objectId[i] != 0) continue;  // object 0: the globe
        const glm::vec4 c = ref.rgba[i];
        ocean += c.b > 1.1f * c.g;
        land += c.g > 1.1f * c.b;
        lo = std::min(lo, luminance(c));
        hi = std::max(hi, luminance(c));
    }
    EXPECT_GT(ocean, 100u);
    EXPECT_GT(land, 100u);
    EXPECT_GT(hi, 2 * lo);
}

}  // namespace

namespace {

// Over the pixels of object `id` whose 3x3 neighbourhood is that object in
// both frames (no silhouette, no coverage difference): the largest
// max-over-RGB |a - ref|, and the reference's peak luminance there.
struct InteriorError {
    std::size_t pixels = 0;
    double maxError = 0, rms = 0, peak = 0;
};
InteriorError interiorError(const Frame& a, const Frame& ref, std::uint32_t id) {
    InteriorError e;
    double sum = 0;
    for (int y = 1; y + 1 < ref.height; ++y)
        for (int x = 1; x + 1 < ref.width; ++x) {
            bool inside = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const std::size_t j = ref.index(x + dx, y + dy);
                    inside = inside && ref.objectId[j] == id && a.objectId[j] == id;
                }
            if (!inside) continue;
            const glm::vec4 r = ref.at(x, y);
            const double d = pixelError(a.at(x, y), r);
            ++e.pixels;
            sum += d * d;
            e.maxError = std::max(e.maxError, d);
            e.peak = std::max(e.peak, luminance(r));
        }
    if (e.pixels) e.rms = std::sqrt(sum / double(e.pixels));
    return e;
}

// reflection-models, under its own Cook-Torrance: two spheres of the same
// 32 x 16 tessellation under the same two directional lights, roughness 0.1
// (sharp) and 0.7 (broad). Beckmann's lobe at r = 0.1 is ~5 deg wide, less
// than one 11.25-deg facet: the vertices sample it badly, and Gouraud's
// interpolated highlight is a star of the wrong height. At r = 0.7 the lobe
// spans several facets and a linear blend of vertex colours follows it.
// Per-pixel (Phong) shading gets both right, so the error is Gouraud's.
TEST_F(Teaching, ReflectionModelsGouraudHurtsASharpCookTorranceLobeMore) {
    RUN_OR_SKIP(r, "reflection-models", "288x112");
    const Frame ref = frame("reflection-models", "reference");
    const Frame gouraud = frame("reflection-models", "raster-gouraud");
    const Frame phong = frame("reflection-models", "raster-phong");
    const std::uint32_t sharp = 0, broad = 2;  // objects 0 and 2 of the scene
    const InteriorError gs = interiorError(gouraud, ref, sharp);
    const InteriorError gb = interiorError(gouraud, ref, broad);
    const InteriorError ps = interiorError(phong, ref, sharp);
    const InteriorError pb = interiorError(phong, ref, broad);
    std::printf(
        "gouraud: sharp max %.4g rms %.4g peak %.4g, broad max %.4g rms %.4g peak %.4g\n"
        "phong:   sharp max %.4g, broad max %.4g\n",
        gs.maxError, gs.rms, gs.peak, gb.maxError, gb.rms, gb.peak, ps.maxError, pb.maxError);
    ASSERT_GT(gs.pixels, 1000u);
    ASSERT_GT(gb.pixels, 1000u);
    // Measured at 288x112 (llvmpipe, Mesa 22.3): Gouraud's largest error on
    // the sharp sphere 2.10 against its peak of 2.16 (97%: the highlight is
    // lost or misplaced), on the broad one 0.057 against 0.29 (20%); RMS
    // 0.105 (4.9% of the peak) against 0.0067 (2.3%). Per-pixel (Phong)
    // shading: 0.41 (19%) and 0.016 (5.5%), what the polygon's normals and
    // positions leave.
    const double sharpShare = gs.maxError / gs.peak, broadShare = gb.maxError / gb.peak;
    EXPECT_GT(sharpShare, 0.6);
    EXPECT_LT(broadShare, 0.4);
    EXPECT_GT(sharpShare, 2.5 * broadShare);
    EXPECT_GT(gs.rms / gs.peak, 1.4 * (gb.rms / gb.peak));
    EXPECT_LT(ps.maxError, 0.4 * gs.maxError);
    EXPECT_LT(pb.maxError / pb.peak, 0.5 * broadShare);
}

// The sphere's mean luminance over its pixels whose normal makes a cosine
// with the view direction (eye to the sphere's centre) in [lo, hi).
double meanLuminanceWhere(const Frame& f, std::uint32_t id, glm::vec3 toEye, double lo, double hi) {
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t p = 0; p < f.pixelCount(); ++p) {
        if (f.objectId[p] != id) continue;
        const double c = glm::dot(f.normal[p], toEye);
        if (c < lo || c >= hi) continue;
        sum += luminance(f.rgba[p]);
        ++n;
    }
    return n ? sum / double(n) : 0.0;
}

// reflection-models rendered exactly under three models (--reflection): what
// its description says to look for, on the broad sphere.
TEST_F(Teaching, ReflectionModelsFresnelRimAndOrenNayarFlatness) {
    std::map<std::string, Frame> f;
    for (const char* m : {"blinn-phong", "cook-torrance", "oren-nayar"}) {
        const fs::path out = dir_ / (std::string(m) + ".exr");
        const auto rr = shell(kCli + " render reflection-models --shading exact --reflection " + m +
                              " --size 288x112 -o " + out.string());
        ASSERT_EQ(rr.code, 0) << rr.out;
        f[m] = shadediff::readFrame(out.string());
    }
    // The broad sphere (object 2, r = 0.7), by the cosine between its normal
    // and the view direction: the rim (< 0.25) and the centre (>= 0.9).
    const glm::vec3 eye(0, 1.2f, 11), centre(3.1f, 0.5f, 0);
    const glm::vec3 v = glm::normalize(eye - centre);
    std::map<std::string, double> rim, mid;
    for (const auto& [m, frame] : f) {
        rim[m] = meanLuminanceWhere(frame, 2, v, 0.0, 0.25);
        mid[m] = meanLuminanceWhere(frame, 2, v, 0.9, 1.01);
        std::printf("broad sphere, %-13s rim %.4g centre %.4g\n", m.c_str(), rim[m], mid[m]);
    }
    // Measured at 288x112: rim / centre 0.0836 / 0.355 under Blinn-Phong,
    // 0.140 / 0.264 under Cook-Torrance, 0.120 / 0.293 under Oren-Nayar.
    // Cook-Torrance's rim is 1.67x Blinn-Phong's (the back light at grazing
    // angles: Schlick's F rises from ks = 0.12 towards 1 and 1/(4 N.V)
    // grows), while its centre is dimmer.
    EXPECT_GT(rim["cook-torrance"], 1.4 * rim["blinn-phong"]);
    EXPECT_LT(mid["cook-torrance"], mid["blinn-phong"]);
    // Oren-Nayar (the same Blinn-Phong specular) is flatter: darker head-on
    // (A = 0.70 at sigma = 0.7) and brighter at the rim, where the key light
    // near the viewer is scattered back: rim / centre 0.41 against 0.24
    // (1.7x).
    EXPECT_LT(mid["oren-nayar"], 0.9 * mid["blinn-phong"]);
    EXPECT_GT(rim["oren-nayar"], 1.2 * rim["blinn-phong"]);
    EXPECT_GT(rim["oren-nayar"] / mid["oren-nayar"], 1.4 * rim["blinn-phong"] / mid["blinn-phong"]);
}
}  // namespace
