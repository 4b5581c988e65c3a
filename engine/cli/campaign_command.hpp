#pragma once
#include <CLI/CLI.hpp>

namespace vibrochute {
// `vibrochute campaign plan|run-case|status|list`: registers the subcommands, run by callbacks.
void add_campaign_command(CLI::App& app);
}  // namespace vibrochute
