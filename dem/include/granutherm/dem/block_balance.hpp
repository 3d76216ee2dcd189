// SPDX-License-Identifier: MIT
// Contiguous ranges of particle blocks per thread, with a cost per block that varies (the touching share,
// an analytic wall's query cost from region to region): after each force pass the cuts move toward equal
// measured time per thread. Each thread works on its own particles in every loop of a step (drift, their
// pair and wall slots, gather, kick), so what it reads was mostly written by its own core: handing blocks
// out dynamically, or splitting each loop evenly on its own, cost more in cache traffic between the cores
// than the imbalance it removed. Which thread does a block never changes a result: each block has its own
// sums.
#pragma once

#include <algorithm>
#include <vector>

namespace gt::dem::detail {

class BlockBalance {
 public:
  /// Cuts for `threads` threads over `blocks` blocks (equal shares when the thread count changed).
  void prepare(int threads, int blocks) {
    if (static_cast<int>(cut_.size()) != threads + 1) {
      cut_.resize(threads + 1);
      for (int t = 0; t <= threads; ++t) cut_[t] = static_cast<double>(t) / threads;
    }
    time_.assign(threads, 0.0);
    first_.resize(threads + 1);
    for (int t = 0; t <= threads; ++t) first_[t] = static_cast<int>(cut_[t] * blocks + 0.5);
    first_[threads] = blocks;
  }
  int begin(int t) const { return first_[t]; }
  int end(int t) const { return first_[t + 1]; }
  /// The time thread t took for its range (each thread writes its own entry).
  void record(int t, double seconds) { time_[t] = seconds; }
  /// Serial, after the pass: new cuts from the measured cost density, half way from the old ones (damped).
  void rebalance() {
    const int T = static_cast<int>(time_.size());
    if (T < 2) return;
    std::vector<double> density(T), width(T);
    double total = 0.0, known = 0.0, known_width = 0.0;
    for (int t = 0; t < T; ++t) {
      width[t] = cut_[t + 1] - cut_[t];
      total += time_[t];
      if (width[t] > 0.0 && time_[t] > 0.0) known += time_[t], known_width += width[t];
    }
    if (!(total > 0.0) || !(known_width > 0.0)) return;
    for (int t = 0; t < T; ++t)
      density[t] = width[t] > 0.0 && time_[t] > 0.0 ? time_[t] / width[t] : known / known_width;
    // cumulative cost over [0, 1], then its inverse at equal shares
    std::vector<double> next(cut_);
    double acc = 0.0, whole = 0.0;
    for (int t = 0; t < T; ++t) whole += density[t] * width[t];
    int t = 0;
    for (int k = 1; k < T; ++k) {
      const double target = whole * k / T;
      while (t < T - 1 && acc + density[t] * width[t] < target) acc += density[t] * width[t], ++t;
      const double ideal = cut_[t] + (target - acc) / density[t];
      next[k] = 0.5 * (cut_[k] + std::clamp(ideal, 0.0, 1.0));
    }
    for (int k = 1; k < T; ++k) next[k] = std::max(next[k], next[k - 1]);
    cut_ = next;
  }

 private:
  std::vector<double> cut_;   // thread t's share is [cut_[t], cut_[t+1]) of the blocks
  std::vector<double> time_;  // seconds of each thread's range in the last pass
  std::vector<int> first_;    // the cuts in blocks for this pass
};

}  // namespace gt::dem::detail
