// The small interface behind which the two headless GL backends live. Only
// raster/ sees it. Creating a context makes it current on the calling thread
// and loads every GL 4.5 core entry point through the backend's
// GetProcAddress (glad); the loader's function pointers are process-global,
// so one context is in use at a time.
#pragma once

#include <memory>
#include <string>

#include "raster/rasterizer.h"

namespace shadediff::raster {

class GlContext {
public:
    virtual ~GlContext() = default;
    // "osmesa: 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string describe() const;
    Backend backend() const { return backend_; }
    // Makes the context current on the calling thread again (after another
    // was); throws Error(RenderFailure) naming the backend.
    virtual void makeCurrent() = 0;

protected:
    explicit GlContext(Backend b) : backend_(b) {}
    // After the context is current: loads GL through `getProcAddress` and
    // checks the version; throws Error(RenderFailure) naming the backend.
    void loadGl(void* (*getProcAddress)(const char*));

private:
    Backend backend_;
};

// Throws Error(RenderFailure) "raster: cannot create an EGL context: ..." when
// the backend cannot give a GL 4.5 core context.
std::unique_ptr<GlContext> createOsMesaContext();
std::unique_ptr<GlContext> createEglContext();
std::unique_ptr<GlContext> createContext(Backend backend);

// A context of `backend` for a Rasterizer on this thread: the thread's kept
// context, made current, when no other Rasterizer holds it, else a new one
// (kept if the thread has none). Creating a context (and loading the entry
// points) is the largest fixed cost of a small render; a suite or a sweep
// pays it once per thread. The kept context is destroyed when the thread ends.
std::shared_ptr<GlContext> acquireContext(Backend backend);

}  // namespace shadediff::raster
