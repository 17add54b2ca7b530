// The subcommands. Each registers its options on the CLI11 app; runSelected
// runs the one the user chose and returns its exit code.
#pragma once

#include <CLI/CLI.hpp>

namespace shadediff::cli {

void registerCommands(CLI::App& app);
int runSelected(CLI::App& app);

}  // namespace shadediff::cli
