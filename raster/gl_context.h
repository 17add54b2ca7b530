// The small interface behind which the two headless GL backends live. Only
// raster/ sees it. Creating a context makes it current on the calling thread
// and loads every GL 4.5 core entry point through the backend's
// GetProcAddress (glad); the loader's function pointers are process-global,
// so one context is in use at a time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "raster/rasterizer.h"

namespace shadediff::raster {

// GL objects a Rasterizer hands back to its context when it ends, for the
// next Rasterizer on the same context (run's modes, sweep's configurations):
// render-target textures by format and size, so the next one pays neither
// the allocation nor the first-touch page faults (~3 ms/MiB on this VM), and
// linked generated programs by source key, so it pays no compile and keeps
// the machine code llvmpipe generates for a program at its first draw.
// Idle objects are bounded (kMaxIdleBytes of textures, kMaxIdlePrograms
// programs); the least recently handed back go first. Every call needs the
// owning context current. The objects die with the context.
class ContextPool {
public:
    static constexpr std::size_t kMaxIdleBytes = std::size_t(512) << 20;
    static constexpr std::size_t kMaxIdlePrograms = 16;
    // An idle texture of exactly this kind (GL internal format, pixels,
    // samples; 1 = not multisampled), taken out of the pool; 0 if none.
    unsigned takeTexture(unsigned format, int width, int height, int samples);
    // `bytes`: the texture's size, for the bound.
    void giveTexture(unsigned id, unsigned format, int width, int height, int samples,
                     std::size_t bytes);
    // An idle program linked from sources with this ProgramSource::key; 0 if none.
    unsigned takeProgram(const std::string& key);
    void giveProgram(unsigned id, const std::string& key);

private:
    struct Idle {
        std::string key;    // "t:format:width:height:samples" or "p:" + source key
        unsigned id;        // GL name
        std::size_t bytes;  // textures: their size; programs: 0
        std::uint64_t age;  // when handed back (a counter)
    };
    unsigned take(const std::string& key);
    void give(Idle idle);
    void trim();
    std::vector<Idle> idle_;
    std::uint64_t clock_ = 0;
};

class GlContext {
public:
    virtual ~GlContext() = default;
    // "osmesa: 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string describe() const;
    Backend backend() const { return backend_; }
    // Makes the context current on the calling thread again (after another
    // was); throws Error(RenderFailure) naming the backend.
    virtual void makeCurrent() = 0;
    // What Rasterizers left with this context for the next one.
    ContextPool pool;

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
