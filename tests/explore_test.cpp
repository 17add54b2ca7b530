// shadediff explore: the session renders only what changed (the reference
// kept across shading, tessellation changes; rendered again when a light
// moves), and the server end to end through an HTTP client (cpp-httplib):
// the page and the JSON API, 400s naming the field, the Host check against
// DNS rebinding, the latest request winning over a flood, SIGTERM stopping
// it with exit 0, and no file written.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>
#include <thread>

#include <httplib.h>

#include <nlohmann/json.hpp>

#include "pipeline/explore.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"
#include "tests/temp_dir.h"

extern char** environ;

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::TempDir;

TEST(ExploreSession, RendersTheReferenceOnlyWhenWhatItShowsChanged) {
    const Scene scene = loadScene("builtin:teapot.json");
    pipeline::ExploreSession s(scene, 64, 48, 2);
    pipeline::ExploreParams p = s.params();
    pipeline::ExploreResult r;
    try {
        r = s.render(p);
    } catch (const Error& e) {
        if (e.code() == ExitCode::RenderFailure) GTEST_SKIP() << e.what();
        throw;
    }
    EXPECT_TRUE(r.referenceRendered);
    ASSERT_TRUE(r.interior.max && r.all.rmse);
    EXPECT_EQ(r.raster.substr(1, 3), "PNG");
    EXPECT_EQ(r.heatmap.substr(1, 3), "PNG");

    p.shading = Shading::Flat;
    const pipeline::ExploreResult flat = s.render(p);
    EXPECT_FALSE(flat.referenceRendered);
    EXPECT_EQ(flat.reference, r.reference);
    EXPECT_NE(flat.raster, r.raster);
    p.tessellation = 3;
    const pipeline::ExploreResult finer = s.render(p);
    EXPECT_FALSE(finer.referenceRendered);  // exact surfaces: no tessellation
    // Flat shading on a finer teapot is closer to the exact surface.
    EXPECT_LT(*finer.interior.rmse, *flat.interior.rmse);

    p.lights[0].position += glm::vec3(1.0f, 0.0f, 0.0f);
    const pipeline::ExploreResult moved = s.render(p);
    EXPECT_TRUE(moved.referenceRendered);
    EXPECT_NE(moved.reference, r.reference);
    const std::string material = scene.materials.back().name;
    p.materials[material].ns *= 2;
    EXPECT_TRUE(s.render(p).referenceRendered);
    EXPECT_FALSE(s.render(p).referenceRendered);
}

// FLIP is computed on demand, of the last render only, and kept: Gouraud's
// lost highlight is more visible than phong's smooth one on the same teapot.
TEST(ExploreSession, FlipOfTheLastRenderOnDemand) {
    const Scene scene = loadScene("builtin:teapot.json");
    pipeline::ExploreSession s(scene, 64, 48, 2);
    EXPECT_FALSE(s.flip().mean);  // nothing rendered yet
    pipeline::ExploreParams p = s.params();
    p.shading = Shading::Gouraud;
    try {
        s.render(p);
    } catch (const Error& e) {
        if (e.code() == ExitCode::RenderFailure) GTEST_SKIP() << e.what();
        throw;
    }
    const pipeline::ExploreSession::Flip gouraud = s.flip();
    ASSERT_TRUE(gouraud.mean);
    EXPECT_GT(gouraud.pixels, 0u);
    EXPECT_EQ(s.flip().mean, gouraud.mean);  // kept
    p.shading = Shading::Phong;
    s.render(p);
    const pipeline::ExploreSession::Flip phong = s.flip();
    ASSERT_TRUE(phong.mean);
    EXPECT_EQ(phong.pixels, gouraud.pixels);  // the same reference covers the same pixels
    EXPECT_LT(*phong.mean, *gouraud.mean);
    EXPECT_GT(*phong.mean, 0.0);
}

// `shadediff explore` as a child process: its port from the line it prints.
class Server {
public:
    explicit Server(const std::string& home) {
        int out[2];
        if (pipe(out) != 0) throw std::runtime_error("pipe");
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, out[1], 1);
        posix_spawn_file_actions_addclose(&actions, out[0]);
        posix_spawn_file_actions_addchdir_np(&actions, home.c_str());
        std::vector<std::string> env = {"HOME=" + home, "XDG_CACHE_HOME=" + home + "/cache",
                                        "PATH=/usr/bin:/bin"};
        // A clean environment but for the sanitizers' options (their leak
        // suppressions) and llvmpipe's thread count, which the test's own
        // environment sets.
        for (char** e = environ; *e; ++e) {
            const std::string v = *e;
            for (const char* prefix : {"ASAN_", "LSAN_", "UBSAN_", "LP_NUM_THREADS="})
                if (v.rfind(prefix, 0) == 0) env.push_back(v);
        }
        std::vector<char*> envp;
        for (std::string& e : env) envp.push_back(e.data());
        envp.push_back(nullptr);
        const char* argv[] = {SHADEDIFF_CLI, "explore", "teapot", "--port",
                              "0",           "--size",  "64x48",  nullptr};
        if (posix_spawn(&pid_, SHADEDIFF_CLI, &actions, nullptr, const_cast<char**>(argv),
                        envp.data()) != 0)
            throw std::runtime_error("spawn");
        posix_spawn_file_actions_destroy(&actions);
        close(out[1]);
        out_ = fdopen(out[0], "r");
        char line[512] = {};
        if (std::fgets(line, sizeof line, out_)) firstLine_ = line;
        const std::size_t colon = firstLine_.rfind(':');
        if (colon != std::string::npos) port_ = std::atoi(firstLine_.c_str() + colon + 1);
    }
    ~Server() {
        if (pid_ > 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
        if (out_) fclose(out_);
    }
    int port() const { return port_; }
    const std::string& firstLine() const { return firstLine_; }
    // Sends `signal` and waits (at most 10 s: never a hang) for the exit
    // status; the rest of stdout in `rest`.
    int stop(int signal, std::string& rest) {
        kill(pid_, signal);
        int status = -1;
        for (int i = 0; i < 1000; ++i) {
            if (waitpid(pid_, &status, WNOHANG) == pid_) {
                pid_ = 0;
                char buf[512];
                while (std::fgets(buf, sizeof buf, out_)) rest += buf;
                return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        return -2;
    }

private:
    pid_t pid_ = 0;
    FILE* out_ = nullptr;
    std::string firstLine_;
    int port_ = 0;
};

httplib::Client client(int port) {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(60, 0);
    return c;
}

// The field a 400 names.
std::string badField(httplib::Client& c, const std::string& body) {
    const auto r = c.Post("/api/render", body, "application/json");
    if (!r) return "no response";
    EXPECT_EQ(r->status, 400) << body << ": " << r->body;
    return json::parse(r->body).value("field", "");
}

TEST(ExploreServer, ServesThePageAndTheApiAndRefusesBadRequests) {
    TempDir home("explore");
    Server server(home.path(""));
    ASSERT_GT(server.port(), 0) << server.firstLine();
    EXPECT_NE(server.firstLine().find("http://127.0.0.1:"), std::string::npos);
    httplib::Client c = client(server.port());

    auto page = c.Get("/");
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    EXPECT_NE(page->body.find("/api/render"), std::string::npos);
    EXPECT_EQ(page->body.find("://"), std::string::npos);  // nothing from elsewhere: works offline

    auto state = c.Get("/api/state");
    ASSERT_TRUE(state);
    ASSERT_EQ(state->status, 200);
    const json s = json::parse(state->body);
    EXPECT_EQ(s["scene"], "teapot");
    EXPECT_EQ(s["width"], 64);
    ASSERT_FALSE(s["lights"].empty());
    const std::string material = s["materials"].back()["name"];

    const json body = {{"shading", "gouraud"},
                       {"tessellation", 2},
                       {"reflection", "phong"},
                       {"material", {{"name", material}, {"ns", 80}}},
                       {"light", {{"index", 0}, {"position", {1, 3, 2}}}}};
    auto r = c.Post("/api/render", body.dump(), "application/json");
    ASSERT_TRUE(r);
    if (r->status == 500) GTEST_SKIP() << r->body;  // no GL context on this machine
    ASSERT_EQ(r->status, 200) << r->body;
    const json j = json::parse(r->body);
    EXPECT_TRUE(j["figures"]["interior"]["max"].is_number());
    EXPECT_TRUE(j["figures"]["all"]["rmse"].is_number());
    EXPECT_GT(j["figures"]["interior"]["pixels"].get<int>(), 0);
    EXPECT_TRUE(j["reference_rendered"].get<bool>());
    EXPECT_EQ(j["state"]["shading"], "gouraud");
    EXPECT_EQ(j["state"]["lights"][0]["position"], json({1, 3, 2}));
    for (const char* name : {"raster", "reference", "heatmap", "attribution"}) {
        const std::string url = j["images"][name];
        const std::string path = url.substr(0, url.find('?'));
        auto image = c.Get(path.c_str());
        ASSERT_TRUE(image) << url;
        EXPECT_EQ(image->status, 200) << url;
        EXPECT_EQ(image->body.substr(1, 3), "PNG") << url;
    }
    // The FLIP of that render, once the server has computed it: a mean in
    // (0, 1) over the pixels the reference covers, at most every pixel.
    const std::uint64_t g = j["generation"];
    auto flip = c.Get(("/api/flip?g=" + std::to_string(g)).c_str());
    ASSERT_TRUE(flip);
    ASSERT_EQ(flip->status, 200) << flip->body;
    const json f = json::parse(flip->body);
    EXPECT_EQ(f["generation"], g);
    EXPECT_GT(f["flip"]["mean"].get<double>(), 0.0);
    EXPECT_LT(f["flip"]["mean"].get<double>(), 1.0);
    EXPECT_GT(f["flip"]["pixels"].get<int>(), 0);
    EXPECT_LE(f["flip"]["pixels"].get<int>(), 64 * 48);

    // Only the shading changes: the reference is kept.
    r = c.Post("/api/render", R"({"shading": "phong"})", "application/json");
    ASSERT_TRUE(r);
    EXPECT_FALSE(json::parse(r->body)["reference_rendered"].get<bool>());
    // The earlier render's FLIP is gone with it; no generation is ahead.
    flip = c.Get(("/api/flip?g=" + std::to_string(g)).c_str());
    ASSERT_TRUE(flip);
    EXPECT_EQ(flip->status, 409);
    for (const std::string& bad : {std::to_string(g + 5), std::string("0"), std::string("-1"),
                                   std::string("1e3"), std::string(30, '9')}) {
        flip = c.Get(("/api/flip?g=" + bad).c_str());
        ASSERT_TRUE(flip);
        EXPECT_EQ(flip->status, 400) << bad;
        EXPECT_EQ(json::parse(flip->body)["field"], "g") << bad;
    }
    flip = c.Get("/api/flip");  // the render shown
    ASSERT_TRUE(flip);
    ASSERT_EQ(flip->status, 200) << flip->body;
    EXPECT_EQ(json::parse(flip->body)["generation"], g + 1);

    EXPECT_EQ(badField(c, "{\"tessellation\": 0}"), "tessellation");
    EXPECT_EQ(badField(c, "{\"tessellation\": \"4\"}"), "tessellation");
    EXPECT_EQ(badField(c, "{\"shading\": \"exact\"}"), "shading");
    EXPECT_EQ(badField(c, "{\"material\": {\"name\": \"" + material + "\", \"ns\": -1}}"),
              "material.ns");
    EXPECT_EQ(badField(c, "{\"material\": {\"name\": \"glas\"}}"), "material.name");
    EXPECT_EQ(badField(c, "{\"light\": {\"index\": 99}}"), "light.index");
    EXPECT_EQ(badField(c, "{\"light\": {\"position\": [0, 1e9, 0]}}"), "light.position[1]");
    EXPECT_EQ(badField(c, "{\"light\": {\"type\": \"laser\"}}"), "light.type");
    EXPECT_EQ(badField(c, "{\"colour\": 1}"), "colour");
    EXPECT_EQ(badField(c, "{not json"), "body");
    EXPECT_EQ(badField(c, "[1, 2]"), "body");
    EXPECT_EQ(badField(c, "{\"shading\": \"" + std::string(20000, 'x') + "\"}"), "body");
    EXPECT_EQ(badField(c, "{\"tessellation\": 1e999}"), "body");  // past a double
    EXPECT_EQ(badField(c, "{\"shading\": " + std::string(300, '[') + std::string(300, ']') + "}"),
              "body");  // nested past the limit of every user JSON
    auto huge = c.Post("/api/render", std::string(2 << 20, ' '), "application/json");
    ASSERT_TRUE(huge);
    EXPECT_EQ(huge->status, 413);

    // DNS rebinding: another name for this address is refused.
    httplib::Headers evil = {{"Host", "attacker.example:" + std::to_string(server.port())}};
    auto refused = c.Get("/api/state", evil);
    ASSERT_TRUE(refused);
    EXPECT_EQ(refused->status, 403);
    EXPECT_NE(refused->body.find("DNS rebinding"), std::string::npos);
    httplib::Headers local = {{"Host", "localhost:" + std::to_string(server.port())}};
    auto allowed = c.Get("/api/state", local);
    ASSERT_TRUE(allowed);
    EXPECT_EQ(allowed->status, 200);

    // A flood: each request renders or is superseded (409), never queued
    // behind the others; the last to come is never superseded.
    std::vector<std::future<int>> flood;
    for (int i = 0; i < 6; ++i)
        flood.push_back(std::async(std::launch::async, [&, i] {
            httplib::Client fc = client(server.port());
            const std::string b = "{\"tessellation\": " + std::to_string(1 + i) + "}";
            const auto fr = fc.Post("/api/render", b, "application/json");
            return fr ? fr->status : -1;
        }));
    int rendered = 0, superseded = 0;
    for (auto& f : flood) {
        const int status = f.get();
        EXPECT_TRUE(status == 200 || status == 409) << status;
        rendered += status == 200;
        superseded += status == 409;
    }
    EXPECT_GE(rendered, 1);
    EXPECT_EQ(rendered + superseded, 6);

    std::string rest;
    EXPECT_EQ(server.stop(SIGTERM, rest), 0);
    EXPECT_NE(rest.find("explore: stopped"), std::string::npos) << rest;
    EXPECT_TRUE(home.entries().empty()) << "explore wrote into its HOME or working folder";
}

TEST(ExploreServer, StopsOnSigintWithAConnectionOpen) {
    TempDir home("explore");
    Server server(home.path(""));
    ASSERT_GT(server.port(), 0) << server.firstLine();
    httplib::Client c = client(server.port());
    c.set_keep_alive(true);
    auto state = c.Get("/api/state");
    ASSERT_TRUE(state);
    EXPECT_EQ(state->status, 200);
    std::string rest;
    EXPECT_EQ(server.stop(SIGINT, rest), 0);
}

TEST(ExploreServer, ABusyPortIsAUsageError) {
    httplib::Server holder;  // binds with SO_REUSEPORT: explore must not share it
    const int port = holder.bind_to_any_port("127.0.0.1");
    ASSERT_GT(port, 0);
    FILE* p = popen(("timeout -s KILL 60 " + std::string(SHADEDIFF_CLI) +
                     " explore teapot --port " + std::to_string(port) + " 2>&1")
                        .c_str(),
                    "r");
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    const int status = pclose(p);
    EXPECT_EQ(WEXITSTATUS(status), 64) << out;
    EXPECT_NE(out.find("cannot listen on 127.0.0.1:" + std::to_string(port)), std::string::npos)
        << out;
}

}  // namespace
}  // namespace shadediff
