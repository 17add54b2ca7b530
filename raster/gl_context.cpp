#include "raster/gl_context.h"

#include <glad/gl.h>

#include "raster/gl_check.h"
#include "src/error.h"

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
