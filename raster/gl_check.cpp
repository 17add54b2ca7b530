#include "raster/gl_check.h"

#include <glad/gl.h>

#include <mutex>

#include "src/util/error.h"

namespace shadediff::raster {
namespace {

std::mutex debugMutex;
std::string lastDebugMessage;

void GLAD_API_PTR onDebugMessage(GLenum, GLenum type, GLuint, GLenum severity, GLsizei,
                                 const GLchar* message, const void*) {
    if (type != GL_DEBUG_TYPE_ERROR && severity != GL_DEBUG_SEVERITY_HIGH) return;
    std::lock_guard<std::mutex> lock(debugMutex);
    lastDebugMessage = message ? message : "";
}

const char* errorName(GLenum e) {
    switch (e) {
        case GL_INVALID_ENUM:
            return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE:
            return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION:
            return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION:
            return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY:
            return "GL_OUT_OF_MEMORY";
        case GL_STACK_UNDERFLOW:
            return "GL_STACK_UNDERFLOW";
        case GL_STACK_OVERFLOW:
            return "GL_STACK_OVERFLOW";
        default:
            return "unknown GL error";
    }
}

}  // namespace

void glCheck(const char* call) {
    GLenum first = glGetError();
    if (first == GL_NO_ERROR) return;
    while (glGetError() != GL_NO_ERROR) {
    }
    std::string detail;
    {
        std::lock_guard<std::mutex> lock(debugMutex);
        detail.swap(lastDebugMessage);
    }
    throw Error(ExitCode::RenderFailure, std::string("raster: ") + call +
                                             " failed: " + errorName(first) +
                                             (detail.empty() ? "" : " (" + detail + ")"));
}

void installDebugOutput() {
    if (!glDebugMessageCallback) return;
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(onDebugMessage, nullptr);
    glGetError();  // debug output may be unsupported: not an error of ours
}

}  // namespace shadediff::raster
