// SPDX-License-Identifier: MIT
// Each verb registers its sub-command and sets the action to run after parsing.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace gt::app {

using Action = std::function<int()>;

void register_check(CLI::App& app, Action& action);
void register_schema(CLI::App& app, Action& action);
void register_run(CLI::App& app, Action& action);
void register_bench(CLI::App& app, Action& action);
void register_bath(CLI::App& app, Action& action);
void register_thermocouples(CLI::App& app, Action& action);
void register_balance(CLI::App& app, Action& action);
void register_doe(CLI::App& app, Action& action);

/// "granutherm 0.1.0 (git abc123) SUNDIALS 6.4.1, HDF5 1.10.8, Eigen 3.4.0"
std::string version_text();
std::string version_short();  ///< "0.1.0+abc123"

}  // namespace gt::app
