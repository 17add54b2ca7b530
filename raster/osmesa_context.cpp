// OSMesa: Mesa's off-screen GL (llvmpipe). Removed from Mesa >= 25.1; the EGL
// backend covers those systems.
#include <GL/osmesa.h>

#include "raster/gl_context.h"
#include "src/util/error.h"

namespace shadediff::raster {
namespace {

class OsMesaContext : public GlContext {
public:
    OsMesaContext() : GlContext(Backend::OSMesa) {
        // No default framebuffer is drawn to (rendering goes to FBOs), but
        // OSMesaMakeCurrent needs a buffer: a 1x1 RGBA one, no depth.
        const int attributes[] = {OSMESA_FORMAT,
                                  OSMESA_RGBA,
                                  OSMESA_DEPTH_BITS,
                                  0,
                                  OSMESA_STENCIL_BITS,
                                  0,
                                  OSMESA_PROFILE,
                                  OSMESA_CORE_PROFILE,
                                  OSMESA_CONTEXT_MAJOR_VERSION,
                                  4,
                                  OSMESA_CONTEXT_MINOR_VERSION,
                                  5,
                                  0};
        context_ = OSMesaCreateContextAttribs(attributes, nullptr);
        if (!context_)
            throw Error(ExitCode::RenderFailure,
                        "raster: cannot create an OSMesa context: OSMesaCreateContextAttribs "
                        "refused a GL 4.5 core profile (is Mesa's llvmpipe installed?)");
        if (!OSMesaMakeCurrent(context_, buffer_, 0x1401 /* GL_UNSIGNED_BYTE */, 1, 1)) {
            OSMesaDestroyContext(context_);
            throw Error(ExitCode::RenderFailure,
                        "raster: cannot create an OSMesa context: OSMesaMakeCurrent failed");
        }
        loadGl(
            [](const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); });
    }
    ~OsMesaContext() override { OSMesaDestroyContext(context_); }

    void makeCurrent() override {
        if (!OSMesaMakeCurrent(context_, buffer_, 0x1401 /* GL_UNSIGNED_BYTE */, 1, 1))
            throw Error(ExitCode::RenderFailure,
                        "raster: osmesa: OSMesaMakeCurrent failed on a kept context");
    }

private:
    OSMesaContext context_ = nullptr;
    unsigned char buffer_[4] = {};
};

}  // namespace

std::unique_ptr<GlContext> createOsMesaContext() { return std::make_unique<OsMesaContext>(); }

}  // namespace shadediff::raster
