// SPDX-License-Identifier: MIT
// How many threads a step uses: all that OpenMP allows (the cap), unless one thread is faster. On a
// machine whose cores are busy with other jobs, threads that wait for each other at the force pass's
// barriers lose whole time slices, and two threads can take several times as long as one (measured: 20 to
// 95 s against 5.4 s for the same quickstart stretch). The answers are the same bits at any thread count
// (system.hpp), so the choice is free: every `interval` steps a probe times `kProbe` steps with one thread
// and `kProbe` with the cap, and the faster count runs until the next probe; the interval doubles while the
// choice holds (up to kMaxInterval) and starts again at kMinInterval when it changes.
#pragma once

#include <algorithm>

namespace gt::dem::detail {

class ThreadChoice {
 public:
  static constexpr long long kProbe = 64, kMinInterval = 2000, kMaxInterval = 128000;

  /// Threads for the next step, given the cap (omp_get_max_threads()).
  int threads(int cap) {
    if (cap <= 1) return 1;
    if (cap != cap_) *this = ThreadChoice{}, cap_ = cap;
    const long long half = probe_end_ - kProbe;
    if (step_ >= half - kProbe && step_ < half) return 1;  // probe, first half: one thread
    if (step_ >= half && step_ < probe_end_) return cap_;  // probe, second half: the cap
    return chosen();                                       // between probes
  }
  /// After the step: its wall time [s].
  void record(double seconds) {
    if (cap_ <= 1) return;
    if (step_ >= probe_end_ - 2 * kProbe && step_ < probe_end_ - kProbe) one_ += seconds;
    if (step_ >= probe_end_ - kProbe && step_ < probe_end_) many_ += seconds;
    if (++step_ == probe_end_) {
      const int choice = one_ < many_ ? 1 : cap_;
      interval_ = choice == chosen_ ? std::min(2 * interval_, kMaxInterval) : kMinInterval;
      chosen_ = choice;
      one_ = many_ = 0.0;
      probe_end_ = step_ + interval_ + 2 * kProbe;
    }
  }
  int chosen() const { return chosen_ == 0 ? cap_ : chosen_; }

 private:
  int cap_ = 0;
  int chosen_ = 0;  // 0: not probed yet (the cap)
  long long step_ = 0, interval_ = kMinInterval;
  long long probe_end_ = 2 * kProbe;  // the first probe right away
  double one_ = 0.0, many_ = 0.0;
};

}  // namespace gt::dem::detail
