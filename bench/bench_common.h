// What the benchmarks share: the bunny scene both renderers are timed on,
// the median of repeated timings, and a child process timed as a whole.
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>
#include "src/util/clock.h"

extern char** environ;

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

// A child process, as a whole.
struct ProcessRun {
    double wall = 0;       // seconds, spawn to exit
    double cpu = 0;        // seconds, user + sys of the child
    double maxRssMiB = 0;  // the child's peak resident memory
    int exitCode = -1;     // -1: it could not start, or did not exit normally
};

// Runs args (args[0] looked up on PATH) with stdout and stderr to /dev/null.
inline ProcessRun runQuiet(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    ProcessRun r;
    const auto t0 = std::chrono::steady_clock::now();
    pid_t pid = 0;
    if (posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ) == 0) {
        int status = 0;
        rusage usage{};
        wait4(pid, &status, 0, &usage);
        r.wall = secondsSince(t0);
        r.cpu = double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
        r.maxRssMiB = usage.ru_maxrss / 1024.0;
        r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    posix_spawn_file_actions_destroy(&actions);
    return r;
}

}  // namespace shadediff::bench
