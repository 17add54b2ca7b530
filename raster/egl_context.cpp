// EGL without a window system: the device platform (EGL_EXT_platform_device,
// what a headless GPU driver offers), else Mesa's surfaceless platform. The
// context is made current with no surface (EGL_KHR_surfaceless_context).
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <string>
#include <vector>
#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>

#include <cstring>
#endif

#include "raster/gl_context.h"
#include "src/util/error.h"

namespace shadediff::raster {
namespace {

std::string eglErrorName(EGLint e) {
    switch (e) {
        case EGL_SUCCESS:
            return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED:
            return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS:
            return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC:
            return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE:
            return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG:
            return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT:
            return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY:
            return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH:
            return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER:
            return "EGL_BAD_PARAMETER";
        default:
            return "EGL error " + std::to_string(e);
    }
}

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer only: keeps the DRI driver that eglInitialize loaded
// (Mesa's swrast_dri.so, the llvmpipe driver) mapped until the process ends.
// libEGL_mesa dlcloses it at exit; what the driver's globals still hold (two
// 56-byte callocs at swrast_dri.so+0xb8edab and +0xb8edcf in Mesa 22.3) then
// looks unreachable, and LeakSanitizer reports it against the unloaded
// module's addresses, which it misnames as the executable or libopenvdb. A
// pinned driver keeps that memory reachable, as in any process that has not
// unloaded it, and a real leak inside it is reported with the driver's name
// (tests/sanitizer/lsan.supp).
void pinDriDrivers() {
    std::vector<std::string> drivers;
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void* out) {
            const char* name = info->dlpi_name;
            const size_t n = std::strlen(name);
            if (n > 7 && std::strcmp(name + n - 7, "_dri.so") == 0)
                static_cast<std::vector<std::string>*>(out)->push_back(name);
            return 0;
        },
        &drivers);
    for (const std::string& d : drivers) dlopen(d.c_str(), RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
}
#endif

[[noreturn]] void fail(const std::string& what) {
    throw Error(ExitCode::RenderFailure, "raster: cannot create an EGL context: " + what + ": " +
                                             eglErrorName(eglGetError()));
}

class EglContext : public GlContext {
public:
    EglContext() : GlContext(Backend::Egl) {
        auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
            eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (!getPlatformDisplay) fail("no eglGetPlatformDisplayEXT");
        display_ = openDeviceDisplay(getPlatformDisplay);
        if (display_ == EGL_NO_DISPLAY)
            display_ =
                getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (display_ == EGL_NO_DISPLAY) fail("neither the device nor the surfaceless platform");
        EGLint major = 0, minor = 0;
        if (!eglInitialize(display_, &major, &minor)) fail("eglInitialize");
#if defined(__SANITIZE_ADDRESS__)
        pinDriDrivers();
#endif
        if (!eglBindAPI(EGL_OPENGL_API)) fail("eglBindAPI(EGL_OPENGL_API)");
        // A config is optional (EGL_KHR_no_config_context): rendering goes to FBOs.
        const EGLint configAttributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
        EGLConfig config = nullptr;
        EGLint count = 0;
        if (!eglChooseConfig(display_, configAttributes, &config, 1, &count) || count == 0)
            config = EGL_NO_CONFIG_KHR;
        const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                            4,
                                            EGL_CONTEXT_MINOR_VERSION,
                                            5,
                                            EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                            EGL_NONE};
        context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, contextAttributes);
        if (context_ == EGL_NO_CONTEXT) {
            eglTerminate(display_);
            fail("eglCreateContext (GL 4.5 core)");
        }
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
            eglDestroyContext(display_, context_);
            eglTerminate(display_);
            fail("eglMakeCurrent without a surface");
        }
        loadGl([](const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); });
    }
    void makeCurrent() override {
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
            throw Error(ExitCode::RenderFailure,
                        "raster: egl: eglMakeCurrent failed on a kept context");
    }
    ~EglContext() override {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(display_, context_);
        eglTerminate(display_);
    }

private:
    // The first EGL device that gives a display, or EGL_NO_DISPLAY.
    static EGLDisplay openDeviceDisplay(PFNEGLGETPLATFORMDISPLAYEXTPROC getPlatformDisplay) {
        auto queryDevices =
            reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        if (!queryDevices) return EGL_NO_DISPLAY;
        EGLDeviceEXT devices[8];
        EGLint count = 0;
        if (!queryDevices(8, devices, &count)) return EGL_NO_DISPLAY;
        for (EGLint i = 0; i < count; ++i) {
            EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
            if (d == EGL_NO_DISPLAY) continue;
            EGLint major, minor;
            if (eglInitialize(d, &major, &minor)) return d;
        }
        return EGL_NO_DISPLAY;
    }

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> createEglContext() { return std::make_unique<EglContext>(); }

}  // namespace shadediff::raster
