// Model loading speed: every OBJ in the models folder through loadModel (the
// scan, tinyobjloader, the checks, normals with smoothing groups) against
// tinyobjloader alone (tinyobj::LoadObj, triangulating, nothing checked),
// measured in the same run; then the same mesh written as binary PLY, binary
// STL and GLB and read back through loadModel (the scans and assimp), and
// the whole scene a bare model gets (loadScene: framing, the rig).
// Figures are milliseconds per million triangles, medians of kRuns rounds,
// each round one load of every kind in turns (so a slow spell of the host
// falls on all of them); loadModel's ratio to tinyobjloader is taken per
// round and given as the median with its spread.
//
// Usage: model_bench [MODELS_DIR]   (default: models/ of the source tree)
// Prints a table and, as its last line, one JSON object for bench/run.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <tiny_obj_loader.h>

#include "bench/bench_common.h"
#include "src/load/scene_loader.h"
#include "src/mesh/model_loader.h"
#include "src/util/clock.h"
#include "src/util/error.h"

namespace {

using shadediff::Clock;
using shadediff::secondsSince;

namespace fs = std::filesystem;

constexpr int kRuns = 7;

// The seconds of each of `loads` in kRuns alternated rounds (after one
// warm-up of each: the page cache and the allocator), by load and round.
std::vector<std::vector<double>> alternatedSeconds(
    const std::vector<std::function<void()>>& loads) {
    std::vector<std::vector<double>> t(loads.size());
    for (const auto& f : loads) f();
    for (int round = 0; round < kRuns; ++round)
        for (std::size_t k = 0; k < loads.size(); ++k) {
            const auto start = std::chrono::steady_clock::now();
            loads[k]();
            t[k].push_back(secondsSince(start));
        }
    return t;
}

template <typename T>
void put(std::string& out, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof b);
    out.append(b, sizeof b);
}

void writeFile(const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
}

std::string binaryPly(const shadediff::Mesh& m) {
    std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                    std::to_string(m.positions.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                    std::to_string(m.triangles.size()) +
                    "\nproperty list uchar uint vertex_indices\nend_header\n";
    for (const glm::vec3& p : m.positions)
        for (int k = 0; k < 3; ++k) put(s, p[k]);
    for (const glm::uvec3& t : m.triangles) {
        put(s, std::uint8_t(3));
        for (int k = 0; k < 3; ++k) put(s, std::uint32_t(t[k]));
    }
    return s;
}

std::string binaryStl(const shadediff::Mesh& m) {
    std::string s(80, ' ');
    put(s, std::uint32_t(m.triangles.size()));
    for (const glm::uvec3& t : m.triangles) {
        for (int k = 0; k < 3; ++k) put(s, 0.0f);
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 3; ++c) put(s, m.positions[t[k]][c]);
        put(s, std::uint16_t(0));
    }
    return s;
}

std::string glb(const shadediff::Mesh& m) {
    std::string bin;
    for (const glm::uvec3& t : m.triangles)
        for (int k = 0; k < 3; ++k) put(bin, std::uint32_t(t[k]));
    const std::size_t indexBytes = bin.size();
    for (const glm::vec3& p : m.positions)
        for (int k = 0; k < 3; ++k) put(bin, p[k]);
    std::string json =
        R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],)"
        R"( "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0}]}],)"
        R"( "buffers": [{"byteLength": )" +
        std::to_string(bin.size()) + R"(}], "bufferViews": [{"buffer": 0, "byteLength": )" +
        std::to_string(indexBytes) + R"(}, {"buffer": 0, "byteOffset": )" +
        std::to_string(indexBytes) + R"(, "byteLength": )" +
        std::to_string(bin.size() - indexBytes) +
        R"(}], "accessors": [{"bufferView": 0, "componentType": 5125, "count": )" +
        std::to_string(3 * m.triangles.size()) +
        R"(, "type": "SCALAR"}, {"bufferView": 1, "componentType": 5126, "count": )" +
        std::to_string(m.positions.size()) + R"(, "type": "VEC3"}]})";
    while (json.size() % 4) json += ' ';
    std::string s;
    put(s, std::uint32_t(0x46546C67));
    put(s, std::uint32_t(2));
    put(s, std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
    put(s, std::uint32_t(json.size()));
    put(s, std::uint32_t(0x4E4F534A));
    s += json;
    put(s, std::uint32_t(bin.size()));
    put(s, std::uint32_t(0x004E4942));
    return s + bin;
}

struct Row {
    std::string name;
    std::size_t triangles = 0;
    double tinyobj = 0, obj = 0, scene = 0, ply = 0, stl = 0, glb = 0;  // seconds, medians
    std::vector<double> tinyobjRounds, objRounds;                       // seconds, by round
};

double perMillion(double seconds, std::size_t triangles) {
    return 1e3 * seconds / (double(triangles) / 1e6);
}

}  // namespace

int main(int argc, char** argv) {
    const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::path(SHADEDIFF_MODELS_DIR);
    std::vector<fs::path> objs;
    if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir))
            if (e.path().extension() == ".obj") objs.push_back(e.path());
    std::sort(objs.begin(), objs.end());
    if (objs.empty()) {
        std::fprintf(stderr, "model_bench: no .obj in %s (pass the models folder)\n", dir.c_str());
        return 4;
    }
    const fs::path scratch =
        fs::temp_directory_path() / ("shadediff-model-bench-" + std::to_string(getpid()));
    fs::create_directories(scratch);
    std::vector<Row> rows;
    try {
        for (const fs::path& obj : objs) {
            Row r;
            r.name = obj.filename().string();
            const shadediff::Model model = shadediff::loadModel(obj.string());
            r.triangles = model.mesh.triangles.size();
            const fs::path stem = scratch / obj.stem();
            writeFile(stem.string() + ".ply", binaryPly(model.mesh));
            writeFile(stem.string() + ".stl", binaryStl(model.mesh));
            writeFile(stem.string() + ".glb", glb(model.mesh));
            const std::vector<std::vector<double>> t = alternatedSeconds({
                [&] {
                    tinyobj::attrib_t attrib;
                    std::vector<tinyobj::shape_t> shapes;
                    std::vector<tinyobj::material_t> materials;
                    std::string warn, err;
                    tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, obj.c_str(),
                                     obj.parent_path().c_str(), true);
                },
                [&] { shadediff::loadModel(obj.string()); },
                [&] { shadediff::loadScene(obj.string()); },
                [&] { shadediff::loadModel(stem.string() + ".ply"); },
                [&] { shadediff::loadModel(stem.string() + ".stl"); },
                [&] { shadediff::loadModel(stem.string() + ".glb"); },
            });
            using shadediff::bench::median;
            r.tinyobjRounds = t[0];
            r.objRounds = t[1];
            r.tinyobj = median(t[0]), r.obj = median(t[1]), r.scene = median(t[2]);
            r.ply = median(t[3]), r.stl = median(t[4]), r.glb = median(t[5]);
            rows.push_back(r);
        }
    } catch (const shadediff::Error& e) {
        std::fprintf(stderr, "model_bench: %s\n", e.what());
        fs::remove_all(scratch);
        return 4;
    }
    fs::remove_all(scratch);

    std::printf("model loading, ms per million triangles (median of %d alternated rounds), %s\n",
                kRuns, dir.c_str());
    std::printf("%-20s %9s %9s %9s %6s %9s %9s %9s %9s\n", "model", "triangles", "tinyobj",
                "loadModel", "ratio", "as scene", "PLY", "STL", "GLB");
    double tiny = 0, ours = 0;
    std::size_t total = 0;
    // All the models' loads of one round, against tinyobjloader's of the same round.
    std::vector<double> roundRatios(kRuns);
    for (int round = 0; round < kRuns; ++round) {
        double a = 0, b = 0;
        for (const Row& r : rows)
            a += r.objRounds[std::size_t(round)], b += r.tinyobjRounds[std::size_t(round)];
        roundRatios[std::size_t(round)] = a / b;
    }
    for (const Row& r : rows) {
        std::printf("%-20s %9zu %9.0f %9.0f %6.2f %9.0f %9.0f %9.0f %9.0f\n", r.name.c_str(),
                    r.triangles, perMillion(r.tinyobj, r.triangles), perMillion(r.obj, r.triangles),
                    r.obj / r.tinyobj, perMillion(r.scene, r.triangles),
                    perMillion(r.ply, r.triangles), perMillion(r.stl, r.triangles),
                    perMillion(r.glb, r.triangles));
        tiny += r.tinyobj;
        ours += r.obj;
        total += r.triangles;
    }
    const double ratio = shadediff::bench::median(roundRatios);
    std::printf(
        "all %zu models, %zu triangles: tinyobjloader alone %.0f ms/Mtri, loadModel %.0f "
        "ms/Mtri; loadModel / tinyobjloader %.2fx (%.2f-%.2f over %d alternated rounds)\n",
        rows.size(), total, perMillion(tiny, total), perMillion(ours, total), ratio,
        *std::min_element(roundRatios.begin(), roundRatios.end()),
        *std::max_element(roundRatios.begin(), roundRatios.end()), kRuns);
    std::printf(
        "{\"benchmark\": \"model_load\", \"models\": %zu, \"triangles\": %zu, "
        "\"tinyobj_ms_per_mtri\": %.1f, \"load_model_ms_per_mtri\": %.1f, \"ratio\": %.3f, "
        "\"ratio_min\": %.3f, \"ratio_max\": %.3f, \"rounds\": %d",
        rows.size(), total, perMillion(tiny, total), perMillion(ours, total), ratio,
        *std::min_element(roundRatios.begin(), roundRatios.end()),
        *std::max_element(roundRatios.begin(), roundRatios.end()), kRuns);
    for (const Row& r : rows)
        std::printf(
            ", \"%s\": {\"triangles\": %zu, \"tinyobj\": %.1f, \"obj\": %.1f, \"scene\": "
            "%.1f, \"ply\": %.1f, \"stl\": %.1f, \"glb\": %.1f}",
            r.name.c_str(), r.triangles, perMillion(r.tinyobj, r.triangles),
            perMillion(r.obj, r.triangles), perMillion(r.scene, r.triangles),
            perMillion(r.ply, r.triangles), perMillion(r.stl, r.triangles),
            perMillion(r.glb, r.triangles));
    std::printf("}\n");
    return 0;
}
