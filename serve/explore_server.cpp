// The server of `shadediff explore` (serve/explore_server.h).
//
// Threads: httplib's pool runs the handlers; one render thread owns the
// session (its GL context). A POST /api/render puts its parameters in the
// one pending slot, replacing (and answering 409 to) any request still
// waiting there: the latest wins, and the work queued is at most one
// render running and one waiting, however many requests come. The render
// thread publishes each render (Shown, in the order rendered) and, when no
// request waits, the FLIP of the render shown (GET /api/flip waits for
// it). SIGINT and SIGTERM are taken by a thread of their own (sigwait),
// which stops the server; serveExplore then returns.
#include "serve/explore_server.h"

#include <pthread.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <httplib.h>

#include "pipeline/explore.h"
#include "report/explore_api.h"
#include "src/util/embedded.h"
#include "src/util/error.h"

namespace shadediff {
namespace explore_files {
extern const EmbeddedFile kFiles[];
extern const std::size_t kFileCount;
}  // namespace explore_files

namespace serve {
namespace {

using json = nlohmann::ordered_json;
using pipeline::ExploreParams;

// httplib itself refuses a body over kPayloadCeiling with 413; one over
// report::kMaxExploreBody is a 400 naming the limit.
constexpr std::size_t kPayloadCeiling = 1024 * 1024;
// How long GET /api/flip waits for the render thread (a FLIP takes tens of
// milliseconds; a render queued first comes before it).
constexpr int kFlipWaitSeconds = 10;

std::map<std::string, std::string> imagesOf(const pipeline::ExploreResult& r) {
    return {{"raster", r.raster},
            {"reference", r.reference},
            {"heatmap", r.heatmap},
            {"attribution", r.attribution}};
}

// What the page shows now: the last render's images and parameters, and
// the FLIP of that render once the render thread had time for it. Written
// by the render thread only, in the order it rendered.
struct Shown {
    std::mutex mutex;
    std::condition_variable flipped;  // flip or generation changed, or stopping
    std::uint64_t generation = 0;
    std::map<std::string, std::string> images;  // "raster" -> PNG bytes
    ExploreParams params;
    std::optional<pipeline::ExploreSession::Flip> flip;  // of `generation`'s render
    bool stopping = false;

    std::uint64_t publish(const pipeline::ExploreResult& r, const ExploreParams& p) {
        std::lock_guard<std::mutex> lock(mutex);
        images = imagesOf(r);
        params = p;
        flip.reset();
        flipped.notify_all();
        return ++generation;
    }
    void publishFlip(std::uint64_t g, const pipeline::ExploreSession::Flip& f) {
        std::lock_guard<std::mutex> lock(mutex);
        if (g == generation) flip = f;
        flipped.notify_all();
    }
    void stop() {
        std::lock_guard<std::mutex> lock(mutex);
        stopping = true;
        flipped.notify_all();
    }
};

// The render thread's side: one pending request, the latest.
class LatestWins {
public:
    struct Outcome {
        std::optional<pipeline::ExploreResult> result;
        std::string error;  // a render failure
        ExploreParams params;
        std::uint64_t generation = 0;  // Shown's, when rendered
    };
    // Waits for the render of `params`; nullopt when a later request
    // replaced it before it started, or the server stops.
    std::optional<Outcome> submit(const ExploreParams& params) {
        std::unique_lock<std::mutex> lock(mutex_);
        const std::uint64_t id = ++lastId_;
        if (pending_) superseded_.insert(pending_->first);
        pending_ = {id, params};
        wake_.notify_all();
        done_.wait(lock, [&] { return stopping_ || outcomes_.count(id) || superseded_.count(id); });
        if (superseded_.erase(id) || !outcomes_.count(id)) return std::nullopt;
        Outcome o = std::move(outcomes_[id]);
        outcomes_.erase(id);
        return o;
    }
    // The render thread: takes the latest pending request, renders,
    // publishes and answers; with no request waiting, the FLIP of the
    // render shown (session.flip(): the session's last render is Shown's).
    void serve(pipeline::ExploreSession& session, Shown& shown, std::uint64_t shownGeneration) {
        std::uint64_t flipOwed = shownGeneration;  // 0: none (generations count from 1)
        for (;;) {
            std::pair<std::uint64_t, ExploreParams> job;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                wake_.wait(lock, [&] { return stopping_ || pending_ || flipOwed != 0; });
                if (stopping_) return;
                if (!pending_) {
                    lock.unlock();
                    shown.publishFlip(flipOwed, session.flip());
                    flipOwed = 0;
                    continue;
                }
                job = std::move(*pending_);
                pending_.reset();
            }
            Outcome o;
            o.params = job.second;
            flipOwed = 0;
            try {
                o.result = session.render(job.second);
                o.generation = shown.publish(*o.result, o.params);
                flipOwed = o.generation;
            } catch (const std::exception& e) {
                o.error = e.what();
            }
            std::lock_guard<std::mutex> lock(mutex_);
            outcomes_[job.first] = std::move(o);
            done_.notify_all();
        }
    }
    void stop() {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        wake_.notify_all();
        done_.notify_all();
    }

private:
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    std::optional<std::pair<std::uint64_t, ExploreParams>> pending_;
    std::map<std::uint64_t, Outcome> outcomes_;
    std::set<std::uint64_t> superseded_;
    std::uint64_t lastId_ = 0;
    bool stopping_ = false;
};

void sendJson(httplib::Response& res, int status, const json& j) {
    res.status = status;
    res.set_content(j.dump(), "application/json");
    res.set_header("Cache-Control", "no-store");
}

// The server: the session on its render thread, the routes, the Host check.
class ExploreServer {
public:
    ExploreServer(const ExploreServerOptions& o, const Scene& scene) : options_(o), scene_(scene) {}

    // Serves until SIGINT or SIGTERM (blocked by the caller: `signals`).
    void run(const sigset_t& signals) {
        bindPort();
        startRenderer();
        routes();
        std::thread signalThread([&] {
            int got = 0;
            sigwait(&signals, &got);
            queue_.stop();
            shown_.stop();
            server_.stop();
        });
        if (options_.listening) options_.listening(port_);
        server_.listen_after_bind();
        // Stopped by a signal (or the listener failed): wake the signal
        // thread if it still waits, and the render thread.
        queue_.stop();
        shown_.stop();
        pthread_kill(signalThread.native_handle(), SIGTERM);
        signalThread.join();
        renderer_.join();
    }

private:
    void bindPort() {
        // SO_REUSEADDR without httplib's SO_REUSEPORT: a port another server
        // holds is refused, not shared.
        server_.set_socket_options([](socket_t sock) {
            int yes = 1;
            setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
        });
        server_.set_payload_max_length(kPayloadCeiling);
        server_.set_read_timeout(5, 0);
        server_.set_write_timeout(5, 0);
        server_.set_keep_alive_timeout(1);  // a kept connection holds a thread a second at most
        const std::string& h = options_.host;
        port_ = options_.port == 0 ? server_.bind_to_any_port(h)
                                   : (server_.bind_to_port(h, options_.port) ? options_.port : -1);
        if (port_ < 0)
            throw Error(ExitCode::Usage, "explore: cannot listen on " + h + ":" +
                                             std::to_string(options_.port) +
                                             " (in use, or not this machine's)");
        // The Host header a browser sends for this server: DNS rebinding
        // sends another name for the same address, which is refused.
        const std::string port = ":" + std::to_string(port_);
        hosts_ = {h + port, "127.0.0.1" + port, "localhost" + port, "[::1]" + port};
    }

    // The render thread owns the session (its GL context is that thread's)
    // and renders once at the start: the page has images at once, and a
    // machine without a GL context fails here (exit 5), not per request.
    void startRenderer() {
        renderer_ = std::thread([this] {
            std::uint64_t first = 0;
            try {
                auto s = std::make_unique<pipeline::ExploreSession>(
                    scene_, options_.width, options_.height, options_.threads, options_.backend);
                first = shown_.publish(s->render(s->params()), s->params());
                session_ = std::move(s);
            } catch (...) {
                failure_ = std::current_exception();
            }
            started_.set_value();
            if (session_) queue_.serve(*session_, shown_, first);
        });
        started_.get_future().wait();
        if (failure_) {
            renderer_.join();
            std::rethrow_exception(failure_);
        }
    }

    void routes() {
        server_.set_pre_routing_handler(
            [this](const httplib::Request& req, httplib::Response& res) {
                const std::string host = req.get_header_value("Host");
                if (hosts_.count(host)) return httplib::Server::HandlerResponse::Unhandled;
                sendJson(res, 403,
                         {{"error", "Host \"" + host +
                                        "\" is not this server's (DNS rebinding is refused): use "
                                        "http://" +
                                        options_.host + ":" + std::to_string(port_) + "/"}});
                return httplib::Server::HandlerResponse::Handled;
            });
        server_.Get("/", [](const httplib::Request&, httplib::Response& res) {
            res.set_content(embeddedText({explore_files::kFiles, explore_files::kFileCount},
                                         "explore.html", "explore"),
                            "text/html; charset=utf-8");
        });
        server_.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
            std::lock_guard<std::mutex> lock(shown_.mutex);
            json j = report::exploreStateJson(*session_, shown_.params);
            j["generation"] = shown_.generation;
            sendJson(res, 200, j);
        });
        server_.Post("/api/render", [this](const httplib::Request& req, httplib::Response& res) {
            render(req, res);
        });
        server_.Get("/api/flip", [this](const httplib::Request& req, httplib::Response& res) {
            flip(req, res);
        });
        server_.Get(R"(/images/(raster|reference|heatmap|attribution)\.png)",
                    [this](const httplib::Request& req, httplib::Response& res) {
                        std::lock_guard<std::mutex> lock(shown_.mutex);
                        const auto it = shown_.images.find(req.matches[1]);
                        res.set_content(it->second, "image/png");
                        res.set_header("Cache-Control", "no-store");
                    });
        server_.set_error_handler([](const httplib::Request&, httplib::Response& res) {
            if (res.body.empty())
                sendJson(res, res.status, {{"error", "HTTP " + std::to_string(res.status)}});
        });
    }

    void render(const httplib::Request& req, httplib::Response& res) {
        ExploreParams p;
        try {
            std::lock_guard<std::mutex> lock(shown_.mutex);
            p = report::parseExploreBody(req.body, shown_.params, session_->lightBounds());
        } catch (const report::BadField& b) {
            sendJson(res, 400, {{"error", b.field + ": " + b.message}, {"field", b.field}});
            return;
        }
        const std::optional<LatestWins::Outcome> o = queue_.submit(p);
        if (!o) {
            sendJson(res, 409, {{"error", "superseded by a later request"}, {"superseded", true}});
            return;
        }
        if (!o->result) {
            sendJson(res, 500, {{"error", o->error}});
            return;
        }
        json j = report::exploreResultJson(*o->result, o->generation);
        j["state"] = report::exploreStateJson(*session_, o->params);
        sendJson(res, 200, j);
    }

    // GET /api/flip?g=N: the FLIP of generation N's render (default: the
    // one shown), once the render thread has computed it; 409 when a later
    // render replaced N first, 400 for a generation not rendered yet.
    void flip(const httplib::Request& req, httplib::Response& res) {
        std::unique_lock<std::mutex> lock(shown_.mutex);
        std::uint64_t g = shown_.generation;
        if (req.has_param("g")) {
            const std::optional<std::uint64_t> asked =
                report::parseGeneration(req.get_param_value("g"));
            if (!asked || *asked > shown_.generation || *asked == 0) {
                sendJson(res, 400,
                         {{"error", "g: not a generation rendered (1 to " +
                                        std::to_string(shown_.generation) + ")"},
                          {"field", "g"}});
                return;
            }
            g = *asked;
        }
        shown_.flipped.wait_for(lock, std::chrono::seconds(kFlipWaitSeconds), [&] {
            return shown_.stopping || shown_.generation != g || shown_.flip;
        });
        if (shown_.generation != g) {
            sendJson(res, 409, {{"error", "superseded by a later render"}, {"superseded", true}});
            return;
        }
        if (!shown_.flip) {
            sendJson(res, 503,
                     {{"error", "the FLIP of generation " + std::to_string(g) +
                                    " is not ready (the server is busy or stopping)"}});
            return;
        }
        sendJson(res, 200, report::exploreFlipJson(*shown_.flip, g));
    }

    const ExploreServerOptions& options_;
    const Scene& scene_;
    int port_ = -1;
    httplib::Server server_;
    std::set<std::string> hosts_;
    LatestWins queue_;
    Shown shown_;
    std::unique_ptr<pipeline::ExploreSession> session_;
    // The render thread's start: the session and its first render shown, or
    // the failure, then started_.
    std::exception_ptr failure_;
    std::promise<void> started_;
    std::thread renderer_;
};

}  // namespace

sigset_t prepareExploreProcess() {
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    // Nothing written: no program binaries (the session asks for none) and
    // no Mesa shader cache, unless the user set its variable.
    setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
    return signals;
}

void serveExplore(const Scene& scene, const ExploreServerOptions& options,
                  const sigset_t& signals) {
    ExploreServer server(options, scene);
    server.run(signals);
}

}  // namespace serve
}  // namespace shadediff
