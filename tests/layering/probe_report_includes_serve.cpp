// Layering probe (tests/CMakeLists.txt): compiled with the include path of
// shadediff::report alone.
#include "serve/explore_server.h"
