// Layering probe (tests/CMakeLists.txt): compiled with the include path of
// shadediff::compare alone.
#include "raster/rasterizer.h"
