// `shadediff suite MANIFEST` and `shadediff suite merge DIR...`: regression
// suites, their shards and the merge (suite_command.cpp, docs/suite.md).
#pragma once

#include "cli/common.h"

namespace shadediff::cli {

std::vector<Command> registerSuiteCommands(CLI::App& app);

}  // namespace shadediff::cli
