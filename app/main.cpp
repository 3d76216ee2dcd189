// SPDX-License-Identifier: MIT
// granutherm: coupled DEM + heat model of the solids-conveying section of single-screw extruders.
// Exit codes (docs/design.md#exit-codes): 0 ok, 2 bad input, 3 simulation failed, 130 interrupted.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "granutherm/common/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"granutherm: granule heating in the feed section of single-screw extruders (DEM + heat)"};
  app.set_version_flag("--version", gt::app::version_text());
  app.require_subcommand(1);
  gt::app::Action action;
  gt::app::register_run(app, action);
  gt::app::register_check(app, action);
  gt::app::register_schema(app, action);
  gt::app::register_bench(app, action);
  gt::app::register_bath(app, action);
  gt::app::register_thermocouples(app, action);
  gt::app::register_balance(app, action);
  gt::app::register_doe(app, action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message
    return gt::kExitBadInput;
  }
  try {
    return action ? action() : gt::kExitOk;
  } catch (const gt::ConfigError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return gt::kExitBadInput;
  } catch (const gt::Interrupted& e) {
    fmt::print(stderr, "{}\n", e.what());
    return gt::kExitInterrupted;
  } catch (const gt::SimulationError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return gt::kExitSimulationFailed;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return gt::kExitSimulationFailed;
  }
}
