#include "raster/gl_context.h"

#include <glad/gl.h>

#include <algorithm>

#include "raster/gl_check.h"
#include "src/util/error.h"

namespace shadediff::raster {

const char* toString(Backend b) { return b == Backend::OSMesa ? "osmesa" : "egl"; }

std::string GlContext::describe() const {
    auto str = [](GLenum e) {
        const GLubyte* s = glGetString(e);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return std::string(toString(backend_)) + ": " + str(GL_VERSION) + ", " + str(GL_RENDERER);
}

void GlContext::loadGl(void* (*getProcAddress)(const char*)) {
    int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(getProcAddress));
    if (version == 0)
        throw Error(ExitCode::RenderFailure, std::string("raster: ") + toString(backend_) +
                                                 ": cannot load the GL entry points");
    if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 45)
        throw Error(ExitCode::RenderFailure, std::string("raster: ") + toString(backend_) +
                                                 ": OpenGL 4.5 core needed, " + "the context has " +
                                                 std::to_string(GLAD_VERSION_MAJOR(version)) + "." +
                                                 std::to_string(GLAD_VERSION_MINOR(version)));
    installDebugOutput();
}

namespace {
std::string textureKey(unsigned format, int width, int height, int samples) {
    return "t:" + std::to_string(format) + ":" + std::to_string(width) + ":" +
           std::to_string(height) + ":" + std::to_string(samples);
}
}  // namespace

unsigned ContextPool::take(const std::string& key) {
    // The most recently handed back of its kind.
    auto best = idle_.end();
    for (auto it = idle_.begin(); it != idle_.end(); ++it)
        if (it->key == key && (best == idle_.end() || it->age > best->age)) best = it;
    if (best == idle_.end()) return 0;
    const unsigned id = best->id;
    idle_.erase(best);
    return id;
}

void ContextPool::give(Idle idle) {
    idle.age = ++clock_;
    idle_.push_back(std::move(idle));
    trim();
}

void ContextPool::trim() {
    for (;;) {
        std::size_t bytes = 0, programs = 0;
        for (const Idle& i : idle_) {
            bytes += i.bytes;
            programs += i.key[0] == 'p';
        }
        const bool textures = bytes > kMaxIdleBytes, progs = programs > kMaxIdlePrograms;
        if (!textures && !progs) return;
        // The oldest of the kind over its bound.
        auto oldest = idle_.end();
        for (auto it = idle_.begin(); it != idle_.end(); ++it)
            if ((it->key[0] == 'p' ? progs : textures) &&
                (oldest == idle_.end() || it->age < oldest->age))
                oldest = it;
        if (oldest->key[0] == 'p')
            glDeleteProgram(oldest->id);
        else
            glDeleteTextures(1, &oldest->id);
        idle_.erase(oldest);
    }
}

unsigned ContextPool::takeTexture(unsigned format, int width, int height, int samples) {
    return take(textureKey(format, width, height, samples));
}

void ContextPool::giveTexture(unsigned id, unsigned format, int width, int height, int samples,
                              std::size_t bytes) {
    give({textureKey(format, width, height, samples), id, bytes, 0});
}

unsigned ContextPool::takeProgram(const std::string& key) { return take("p:" + key); }

void ContextPool::giveProgram(unsigned id, const std::string& key) { give({"p:" + key, id, 0, 0}); }

std::unique_ptr<GlContext> createContext(Backend backend) {
    return backend == Backend::OSMesa ? createOsMesaContext() : createEglContext();
}

std::shared_ptr<GlContext> acquireContext(Backend backend) {
    thread_local std::shared_ptr<GlContext> kept[2];  // by backend
    std::shared_ptr<GlContext>& k = kept[backend == Backend::OSMesa ? 0 : 1];
    if (k && k.use_count() == 1) {
        k->makeCurrent();
        return k;
    }
    std::shared_ptr<GlContext> fresh = createContext(backend);
    if (!k) k = fresh;
    return fresh;
}

}  // namespace shadediff::raster
