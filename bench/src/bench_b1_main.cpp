// SPDX-License-Identifier: MIT
// granutherm_bench_b1 [-j N] [--steps S] [--warmup W] [--law hertz_mindlin|hysteretic] [--start DUMP]
//                     [--generate N] [--heat] [--verbose] [--profile]
//                     [--pellets L_OVER_D [--granules N]]   (pellet-bed mode; L_OVER_D 0 = spheres)
// Runs B1 (--heat: its heat variant, "b1-heat") and prints the contract lines
// (last: "b1: P particles, S steps, T threads, R particle-steps/s", "b1-heat: ..." for --heat).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "granutherm/bench/b1.hpp"
#include "granutherm/bench/pellets.hpp"
#include "granutherm/common/error.hpp"

int main(int argc, char** argv) {
  setenv("GT_FIXED_THREADS", "1", 1);  // time the thread count given (no fall-back: thread_choice.hpp)
  gt::bench::B1Options o;
  bool verbose = false;
  bool pellets = false;
  gt::bench::PelletOptions po;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw gt::ConfigError("", 0, 0, a, "", "needs a value");
        return argv[++i];
      };
      if (a == "-j" || a == "--threads")
        o.threads = std::stoi(value());
      else if (a == "--steps")
        o.steps = std::stoll(value());
      else if (a == "--warmup")
        o.warmup = std::stoll(value());
      else if (a == "--law")
        o.law = value();
      else if (a == "--start")
        o.start_state = value();
      else if (a == "--generate")
        o.generate = std::stoll(value());
      else if (a == "--pellets")
        pellets = true, po.length_ratio = std::stod(value());
      else if (a == "--granules")
        po.granules = std::stoll(value());
      else if (a == "--heat")
        o.heat = true;
      else if (a == "--verbose")
        verbose = true;
      else if (a == "--profile")
        o.profile = true;
      else if (a == "-h" || a == "--help") {
        std::cout
            << "usage: granutherm_bench_b1 [-j N] [--steps S] [--warmup W] [--law hertz_mindlin|hysteretic]"
               " [--start DUMP] [--generate N] [--heat] [--verbose] [--profile] [--pellets L_OVER_D "
               "[--granules N]]\n";
        return 0;
      } else
        throw gt::ConfigError("", 0, 0, a, "", "unknown option (see --help)");
    }
    if (pellets) {
      po.threads = o.threads;
      if (o.steps != gt::bench::B1Options{}.steps) po.steps = o.steps;
      if (o.warmup != gt::bench::B1Options{}.warmup) po.warmup = o.warmup;
      gt::bench::print(gt::bench::run_pellets(po), std::cout);
      return 0;
    }
    const gt::bench::B1Result r = gt::bench::run_b1(o);
    if (verbose) {
      std::printf(
          "b1 info: law %s, wall %.3f s, rebuilds %lld, peak RSS %.1f MiB (%.0f B/sphere), RSS increase "
          "%.0f B/sphere, ledger residual %.2e\n",
          r.law.c_str(), r.wall_s, r.rebuilds, r.peak_rss_bytes / 1048576.0,
          r.peak_rss_bytes / static_cast<double>(r.particles),
          r.rss_increase_bytes / static_cast<double>(r.particles), r.ledger_residual_rel);
      if (r.heat)
        std::printf("b1-heat info: conduction pass %.3f s (%.1f %% of the timed wall time)\n", r.heat_pass_s,
                    100.0 * r.heat_pass_s / r.wall_s);
    }
    gt::bench::print(r, std::cout);
    return 0;
  } catch (const gt::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return gt::kExitBadInput;
  } catch (const gt::SimulationError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return gt::kExitSimulationFailed;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return gt::kExitBadInput;
  }
}
