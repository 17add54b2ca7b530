// GL errors as shadediff errors. Every GL call that can fail is followed by
// glCheck("glCall"), which drains glGetError and, where the context has debug
// output, adds the driver's own message.
#pragma once

#include <string>

namespace shadediff::raster {

// Throws Error(RenderFailure) "raster: CALL failed: GL_INVALID_OPERATION (driver message)".
void glCheck(const char* call);

// Installs the debug-output callback (GL 4.3+) that keeps the last
// error-type message for glCheck. Harmless where the context has none.
void installDebugOutput();

}  // namespace shadediff::raster
