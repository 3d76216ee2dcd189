// SPDX-License-Identifier: MIT
#include "granutherm/common/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace gt {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long total = std::lround(s);
  if (total >= 3600)
    return fmt::format("{} h {:02d} min", total / 3600, static_cast<int>((total % 3600) / 60));
  if (total >= 60) return fmt::format("{} min {:02d} s", total / 60, static_cast<int>(total % 60));
  return fmt::format("{} s", total);
}

Progress::Progress(double total_s, double thermo_interval_s, std::FILE* out, bool force_batch)
    : total_s_(total_s),
      thermo_interval_s_(thermo_interval_s),
      out_(out),
      terminal_(!force_batch && isatty(fileno(out)) != 0),
      start_(Clock::now()),
      last_print_(start_) {}

double Progress::eta_s(double t_s) const {
  if (!started_) return -1.0;
  const double wall = std::chrono::duration<double>(Clock::now() - first_).count();
  const double done = t_s - first_t_s_;
  // Below 1 % of the total the rate is not yet known.
  if (done <= 0.0 || total_s_ <= 0.0 || done < 0.01 * total_s_) return -1.0;
  return wall * std::max(total_s_ - t_s, 0.0) / done;
}

void Progress::update(double t_s, const std::string& thermo) {
  const auto now = Clock::now();
  if (!started_) started_ = true, first_t_s_ = t_s, first_ = now;
  const double since = std::chrono::duration<double>(now - last_print_).count();
  const double fraction = total_s_ > 0 ? std::clamp(t_s / total_s_, 0.0, 1.0) : 0.0;
  if (terminal_) {
    if (since < 0.2) return;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    fmt::print(out_, "\r[{}{}] {:5.1f} %  t = {:.4g} s  ETA {}  {}\x1b[K", std::string(filled, '#'),
               std::string(kWidth - filled, '.'), 100.0 * fraction, t_s, format_duration(eta_s(t_s)), thermo);
  } else {
    if (printed_header_ && since < thermo_interval_s_) return;
    printed_header_ = true;
    fmt::print(out_, "thermo t = {:.6g} s ({:.1f} %), ETA {}: {}\n", t_s, 100.0 * fraction,
               format_duration(eta_s(t_s)), thermo);
  }
  std::fflush(out_);
  last_print_ = now;
}

void Progress::finish(const std::string& message) {
  if (terminal_) fmt::print(out_, "\r\x1b[K");
  const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
  fmt::print(out_, "{} (wall time {})\n", message, format_duration(wall));
  std::fflush(out_);
}

}  // namespace gt
