// Layering probe (tests/CMakeLists.txt): compiled with the include path of
// shadediff::pipeline alone.
#include "report/run_report.h"
