// What the benchmarks share: the bunny scene both renderers are timed on, and
// the median of repeated timings.
#pragma once

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace shadediff::bench {

// The Stanford bunny at 1024x1024 (bounds (-0.095, 0.033, -0.062) .. (0.061,
// 0.187, 0.059)), one point light, Blinn-Phong, phong shading, 1 spp. The
// camera is the one given to Embree's viewer: eye (-0.017 0.11 0.3), looking
// at (-0.017 0.11 0), up +Y, fov_y 40.
inline std::string bunnySceneText(const std::string& obj) {
    return R"({"image": {"width": 1024, "height": 1024},
      "camera": {"position": [-0.017, 0.11, 0.3], "target": [-0.017, 0.11, 0], "up": [0, 1, 0],
                 "fov_y_deg": 40, "near": 0.01, "far": 10},
      "lights": [{"type": "point", "position": [0.1, 0.3, 0.3], "intensity": 0.15}],
      "materials": {"m": {"kd": [0.7, 0.7, 0.7], "ks": [0.4, 0.4, 0.4], "ns": 40}},
      "objects": [{"type": "mesh", "file": ")" +
           obj + R"(", "material": "m"}],
      "render": {"reflection": "blinn-phong", "shading": "phong", "spp": 1}})";
}

// The bunny OBJ from argv[1] (a models folder) or the default folder;
// empty, after a message on stderr, when it is not there.
inline std::string bunnyPath(int argc, char** argv, const char* program, const char* defaultDir) {
    namespace fs = std::filesystem;
    const fs::path models = argc > 1 ? fs::path(argv[1]) : fs::path(defaultDir);
    const std::string obj = (models / "stanford-bunny.obj").string();
    if (fs::exists(obj)) return obj;
    std::fprintf(stderr, "%s: %s not found (pass the models folder)\n", program, obj.c_str());
    return "";
}

inline double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace shadediff::bench
