// shadediff::serve — `shadediff explore`'s local web server (cpp-httplib)
// over a pipeline::ExploreSession: the page, the JSON API of
// report/explore_api.h (docs/explore.md), the Host-header check against DNS
// rebinding, size limits, and a clean stop on SIGINT or SIGTERM.
#pragma once

#include <signal.h>

#include <functional>
#include <string>

#include "raster/rasterizer.h"
#include "src/scene/scene.h"

namespace shadediff::serve {

struct ExploreServerOptions {
    std::string host = "127.0.0.1";  // another address lets other machines in
    int port = 8765;                 // 0: any free port
    int width = 320, height = 240;   // the images, pixels
    int threads = 0;                 // ray tracer threads; 0: all cores
    raster::Backend backend = raster::Backend::OSMesa;
    // Called once the port is bound and the first render is done, with the
    // port listened on; the server then serves until a stop signal.
    std::function<void(int port)> listening;
};

// Blocks SIGINT and SIGTERM in the calling thread, so that every thread
// started after it (the scene loader's, TBB's, llvmpipe's) inherits the
// mask and only serveExplore's signal thread takes them; turns off Mesa's
// shader cache unless the user set its variable (explore writes nothing).
// Call it first, before anything starts a thread; returns the signals.
sigset_t prepareExploreProcess();

// Serves `scene` until one of `signals` arrives (then returns normally).
// Throws Error(Usage) when the address cannot be listened on, and the
// session's error when the first render fails (no GL context: exit 5).
void serveExplore(const Scene& scene, const ExploreServerOptions& options, const sigset_t& signals);

}  // namespace shadediff::serve
