// Layering probe (tests/CMakeLists.txt): compiled with the include path of
// shadediff::raster alone.
#include "src/scene/scene.h"
