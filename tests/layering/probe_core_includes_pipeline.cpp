// Layering probe (tests/CMakeLists.txt): compiled with the include path of
// shadediff::core alone.
#include "pipeline/run.h"
