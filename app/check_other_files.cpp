// SPDX-License-Identifier: MIT
// `granutherm check` on a file that is not a case: a DoE plan (top-level `plan`) or measured test-stand data
// (top-level `measurement`). Validated as the verb that reads it would, without running or writing
// anything, and the verb is named.
#include <fmt/format.h>

#include <algorithm>

#include "check_other_files.hpp"
#include "granutherm/common/error.hpp"
#include "granutherm/config/case.hpp"
#include "granutherm/config/measured_schema.hpp"
#include "granutherm/coupling/measured_balance.hpp"
#include "granutherm/doe/plan.hpp"
#include "granutherm/doe/study.hpp"

namespace gt::app {

namespace {

bool has_key(const std::vector<std::string>& keys, const char* k) {
  return std::find(keys.begin(), keys.end(), k) != keys.end();
}

// --set changes case keys; a plan changes its base case with plan.set, measured data are as measured.
void refuse_sets(const std::string& file, const std::vector<std::string>& sets, const char* how) {
  if (!sets.empty())
    throw ConfigError("--set " + sets.front(), 0, 0, "", "",
                      fmt::format("--set applies to case files; {} is not one ({})", file, how));
}

// Every design point of the plan must give a valid case of its base case: prepare_study checks them all.
int check_plan(const std::string& file) {
  const doe::Plan plan = doe::load_plan(file);
  const doe::Study study = doe::prepare_study(plan, "doe-" + plan.name);
  fmt::print("plan {} ({}): valid; {}; {} factors; {} points, each a valid case of {}\n", plan.name, file,
             study.design.description, plan.factors.size(), study.points.size(), plan.base_case.string());
  fmt::print("run it with: granutherm doe {} [-o OUT] --run [-J N] [-j T] [--fit] [--plot]\n", file);
  return kExitOk;
}

// The balance is a few formulas: computing it checks what the schema cannot (e.g. the bath's consistency).
int check_measured(const std::string& file) {
  const config::ResolvedCase c = config::load_case(file, config::measured_schema());
  const coupling::MeasuredBalance b = coupling::compute_measured_balance(c);
  fmt::print("measured data {} ({}): valid; {} thermocouple pairs\n", b.name, file, b.pairs.size());
  fmt::print("its enthalpy balance: granutherm balance {} [-o balance.json]\n", file);
  return kExitOk;
}

}  // namespace

std::optional<int> check_other_file(const std::string& file, const std::vector<std::string>& sets) {
  const std::vector<std::string> keys = config::top_level_keys(file);
  if (has_key(keys, "case")) return std::nullopt;
  if (has_key(keys, "plan")) {
    refuse_sets(file, sets, "a DoE plan; its plan.set changes the base case");
    return check_plan(file);
  }
  if (has_key(keys, "measurement")) {
    refuse_sets(file, sets, "measured test-stand data");
    return check_measured(file);
  }
  return std::nullopt;
}

}  // namespace gt::app
