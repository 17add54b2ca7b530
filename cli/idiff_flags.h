// idiff's single-dash spellings (-fail, -failpercent, -hardfail, -warn,
// -warnpercent, -hardwarn, -abs, -scale, -od) for `shadediff compare`, with
// idiff's meanings; -o, -p, -q and -v are compare's own short options.
#pragma once

#include <string>
#include <vector>

namespace shadediff::cli {

// argv[1..] with idiff's single-dash spellings after a leading "compare"
// replaced by compare's long options; every other argument as it is.
std::vector<std::string> translateIdiffFlags(int argc, char** argv);

}  // namespace shadediff::cli
