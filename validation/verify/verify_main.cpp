// SPDX-License-Identifier: MIT
// granutherm_verify -- the VERIFICATION studies of validation/: each runs the library on a problem with an
// exact (closed-form, series or independently integrated) solution and prints its data series, the exact
// values and its checks (tolerance, PASS/FAIL) as one JSON object on stdout (format: report.hpp).
// validation/run_all turns that into validation/report/<study>.md and a PNG plot.
//
// Usage: granutherm_verify STUDY        print one study's JSON
//        granutherm_verify --list       the study names, one per line
// Exit code: 0 when the study's checks pass, 1 when one fails, 2 for a bad argument, 3 when it threw.
// Every study runs in seconds on one core (OMP_NUM_THREADS=1 is what run_all sets).
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "report.hpp"

namespace {
const std::vector<std::pair<std::string, std::function<gt::io::Json()>>>& studies() {
  using namespace gt::verify;
  static const std::vector<std::pair<std::string, std::function<gt::io::Json()>>> s = {
      {"restitution", study_restitution},
      {"hertz", study_hertz},
      {"incline", study_incline},
      {"rolling", study_rolling},
      {"energy_dt", study_energy_dt},
      {"conduction_slab", study_conduction_slab},
      {"conduction_cylinder", study_conduction_cylinder},
      {"conduction_sphere", study_conduction_sphere},
      {"two_body", study_two_body},
      {"water_bath", study_water_bath},
  };
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: granutherm_verify STUDY | --list\n";
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--list") {
    for (const auto& [n, f] : studies()) std::cout << n << "\n";
    return 0;
  }
  for (const auto& [n, f] : studies()) {
    if (n != name) continue;
    try {
      const gt::io::Json j = f();
      std::cout << j.dump(1) << "\n";
      return j.at("pass").as_bool() ? 0 : 1;
    } catch (const std::exception& e) {
      std::cerr << "granutherm_verify " << name << ": " << e.what() << "\n";
      return 3;
    }
  }
  std::cerr << "granutherm_verify: unknown study '" << name << "' (see --list)\n";
  return 2;
}
