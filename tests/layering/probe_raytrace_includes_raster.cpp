// Layering probe (tests/CMakeLists.txt): compiled with the include path of
// shadediff::raytrace alone.
#include "raster/rasterizer.h"
