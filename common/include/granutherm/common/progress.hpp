// SPDX-License-Identifier: MIT
// Progress of a long run: on a terminal a one-line bar with the ETA, redrawn a few times a second;
// otherwise (batch logs, CI, Slurm) a plain "thermo" line every `thermo_interval` seconds of wall
// time, since bars garble log files (STYLE.md D.3).
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace gt {

class Progress {
 public:
  /// total: the simulated time to reach [s]; thermo_interval: wall seconds between batch lines.
  Progress(double total_s, double thermo_interval_s, std::FILE* out = stdout, bool force_batch = false);

  /// Report that simulated time `t_s` is reached; `thermo` is the rest of the line (quantities).
  void update(double t_s, const std::string& thermo);
  /// Final line (clears the bar on a terminal).
  void finish(const std::string& message);

  /// ETA in seconds from the rate since the first update (a restarted run starts at its checkpoint's
  /// time, not at 0); negative when unknown.
  double eta_s(double t_s) const;
  bool is_terminal() const { return terminal_; }

 private:
  using Clock = std::chrono::steady_clock;
  double total_s_;
  double thermo_interval_s_;
  std::FILE* out_;
  bool terminal_;
  Clock::time_point start_;
  Clock::time_point last_print_;
  bool printed_header_ = false;
  bool started_ = false;  // the first update seen: its time and clock
  double first_t_s_ = 0.0;
  Clock::time_point first_;
};

/// "1 h 02 min", "3 min 20 s", "12 s"
std::string format_duration(double seconds);

}  // namespace gt
