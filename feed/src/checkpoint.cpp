// SPDX-License-Identifier: MIT
// The feed checkpoint file (docs/restart.md): its header with the case's fingerprint, the FeedState and the
// energy ledger field by field, the checks on reading (magic, version, byte order, checksums, the same
// case), and the restart's fit to the fresh set-up. The System and the samplers write their own parts.
#include "granutherm/feed/checkpoint.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <omp.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "granutherm/common/checkpoint_io.hpp"
#include "granutherm/config/restart_keys.hpp"
#include "granutherm/coupling/dem_checkpoint.hpp"
#include "granutherm/coupling/feed_heat.hpp"
#include "granutherm/dem/checkpoint_error.hpp"
#include "granutherm/feed/run.hpp"
#include "granutherm/io/error.hpp"

namespace gt::feed {

using namespace gt::coupling;  // the DEM <-> heat layer below: FeedHeat, dem_from_case, granule frames

namespace {

// The ledger is written field by field: a member added to it must be added here too.
static_assert(sizeof(dem::EnergyLedger) == 8 * sizeof(double) + 2 * sizeof(std::vector<double>),
              "EnergyLedger changed: update write_ledger/read_ledger");
static_assert(sizeof(FeedState) == 640, "FeedState changed: update write_state/read_state and kFeedVersion");

// The feed checkpoint file (docs/restart.md), a sequence of parts, each in the format of
// common/checkpoint_io.hpp (its magic, u32 version, u32 byte-order mark, its fields, u64 FNV-1a hash of the
// part): the header "GTFEEDCK" (i64 step, f64 time, i32 threads, the case's fingerprint: u64 count, then
// path, canonical value and user text of each key); the System's checkpoint; the samplers `sizes` and
// `places`; the FeedState "GTFEEDST"; with heat, FeedHeat's part ("GTFDHEAT": feed_heat_checkpoint.cpp). Raw
// bytes in machine order (doubles bit-exact).
constexpr char kFeedMagic[9] = "GTFEEDCK";
constexpr char kStateMagic[9] = "GTFEEDST";
constexpr uint32_t kFeedVersion = 6;  // 3: the heat window's end, the FeedHeat part; 4: the outlet plate;
                                      // 5: common/checkpoint_io.hpp parts (the FeedState's own header);
                                      // 6: the revolutions (feed_run.until: stationary), the
                                      // warm start's time origin and screw phase

void write_ledger(ckpt::Writer& w, const dem::EnergyLedger& l) {
  w.pod(l.kinetic), w.pod(l.rotational), w.pod(l.potential), w.pod(l.elastic), w.pod(l.initial_total);
  w.vec(l.dissipated), w.vec(l.wall_work);
  w.pod(l.hook_work), w.pod(l.carried_in), w.pod(l.carried_out);
}
dem::EnergyLedger read_ledger(ckpt::Reader& r) {
  dem::EnergyLedger l;
  l.kinetic = r.pod<double>("ledger"), l.rotational = r.pod<double>("ledger");
  l.potential = r.pod<double>("ledger"), l.elastic = r.pod<double>("ledger");
  l.initial_total = r.pod<double>("ledger");
  r.vec(l.dissipated, "ledger.dissipated");
  r.vec(l.wall_work, "ledger.wall_work");
  l.hook_work = r.pod<double>("ledger"), l.carried_in = r.pod<double>("ledger");
  l.carried_out = r.pod<double>("ledger");
  return l;
}

void write_state(std::ostream& o, const FeedState& s) {
  ckpt::Writer w(o, kStateMagic, kFeedVersion);
  w.pod(s.next_frame), w.pod(s.next_series), w.pod(s.next_sample), w.pod(s.next_insert);
  w.pod(s.next_checkpoint), w.pod(s.next_heat_window);
  w.pod(s.next_id), w.pod(s.prefilled), w.pod(s.inserted);
  w.vec(s.entered);
  w.count(s.departed.size());
  for (const Departure& d : s.departed) {
    w.pod(d.id), w.pod(d.mass_kg), w.pod(d.time_s), w.pod(d.x), w.pod(d.y), w.pod(d.z), w.pod(d.entered_s);
    w.boolean(d.prefilled);
    w.pod(d.T_K);
  }
  w.pod(s.left_total);
  w.boolean(s.measuring);
  write_ledger(w, s.at_start);
  w.pod(s.t_start);
  w.vec(s.seg_diss), w.vec(s.seg_est), w.vec(s.seg_stress), w.vec(s.seg_fill);
  w.pod(s.samples);
  w.vec(s.bin_torque), w.vec(s.bin_steps), w.pod(s.binned_until);
  w.pod(s.torque_sum), w.pod(s.zone_force_sum), w.pod(s.torque_steps), w.pod(s.mass_left_window);
  w.pod(s.particle_steps);
  w.pod(s.plate_gap_sum), w.pod(s.plate_gap_max), w.pod(s.plate_closed_steps), w.pod(s.spin_sum);
  w.count(s.revolutions.size());
  for (const Revolution& r : s.revolutions) {
    w.pod(r.t_start), w.pod(r.t_end), w.pod(r.mass_out), w.pod(r.holdup_start), w.pod(r.holdup_end);
    w.pod(r.torque), w.pod(r.drive_work), w.pod(r.outlet_force), w.pod(r.plate_opening);
  }
  w.pod(s.next_rev), w.pod(s.rev_start), w.pod(s.rev_mass_out), w.pod(s.rev_holdup_start);
  w.pod(s.rev_drive_start), w.pod(s.rev_torque_sum), w.pod(s.rev_force_sum), w.pod(s.rev_gap_sum);
  w.pod(s.rev_steps);
  w.boolean(s.open_due), w.boolean(s.reached);
  w.pod(s.window_rev), w.pod(s.opened_by);
  w.pod(s.t_origin), w.pod(s.screw_omega), w.pod(s.screw_phase_offset), w.pod(s.fill_granules);
  w.finish("feed checkpoint");
}

FeedState read_state(std::istream& in) {
  ckpt::Reader r(in, kStateMagic, kFeedVersion, "feed checkpoint (scenario state)");
  FeedState s;
  s.next_frame = r.pod<double>("clocks"), s.next_series = r.pod<double>("clocks");
  s.next_sample = r.pod<double>("clocks"), s.next_insert = r.pod<double>("clocks");
  s.next_checkpoint = r.pod<double>("clocks"), s.next_heat_window = r.pod<double>("clocks");
  s.next_id = r.pod<long long>("next_id"), s.prefilled = r.pod<long long>("prefilled");
  s.inserted = r.pod<long long>("inserted");
  r.vec(s.entered, "entered");
  const uint64_t nd = r.count("departed");
  for (uint64_t k = 0; k < nd; ++k) {  // a corrupted count ends at the end of the data (truncated)
    Departure d{};
    d.id = r.pod<long long>("departed"), d.mass_kg = r.pod<double>("departed");
    d.time_s = r.pod<double>("departed"), d.x = r.pod<double>("departed"), d.y = r.pod<double>("departed");
    d.z = r.pod<double>("departed"), d.entered_s = r.pod<double>("departed");
    d.prefilled = r.boolean("departed");
    d.T_K = r.pod<double>("departed");
    s.departed.push_back(d);
  }
  s.left_total = r.pod<long long>("left_total");
  s.measuring = r.boolean("measuring");
  s.at_start = read_ledger(r);
  s.t_start = r.pod<double>("t_start");
  r.vec(s.seg_diss, "seg_diss");
  r.vec(s.seg_est, "seg_est");
  r.vec(s.seg_stress, "seg_stress"), r.vec(s.seg_fill, "seg_fill");
  s.samples = r.pod<long long>("samples");
  r.vec(s.bin_torque, "bin_torque"), r.vec(s.bin_steps, "bin_steps");
  s.binned_until = r.pod<double>("binned_until");
  s.torque_sum = r.pod<double>("torque_sum"), s.zone_force_sum = r.pod<double>("zone_force_sum");
  s.torque_steps = r.pod<long long>("torque_steps"), s.mass_left_window = r.pod<double>("mass_left_window");
  s.particle_steps = r.pod<double>("particle_steps");
  s.plate_gap_sum = r.pod<double>("plate_gap_sum"), s.plate_gap_max = r.pod<double>("plate_gap_max");
  s.plate_closed_steps = r.pod<long long>("plate_closed_steps");
  s.spin_sum = r.pod<double>("spin_sum");
  const uint64_t nr = r.count("revolutions");
  for (uint64_t k = 0; k < nr; ++k) {  // a corrupted count ends at the end of the data (truncated)
    Revolution v;
    v.t_start = r.pod<double>("revolution"), v.t_end = r.pod<double>("revolution");
    v.mass_out = r.pod<double>("revolution"), v.holdup_start = r.pod<double>("revolution");
    v.holdup_end = r.pod<double>("revolution"), v.torque = r.pod<double>("revolution");
    v.drive_work = r.pod<double>("revolution"), v.outlet_force = r.pod<double>("revolution");
    v.plate_opening = r.pod<double>("revolution");
    s.revolutions.push_back(v);
  }
  s.next_rev = r.pod<long long>("next_rev"), s.rev_start = r.pod<double>("revolution sums");
  s.rev_mass_out = r.pod<double>("revolution sums"), s.rev_holdup_start = r.pod<double>("revolution sums");
  s.rev_drive_start = r.pod<double>("revolution sums"), s.rev_torque_sum = r.pod<double>("revolution sums");
  s.rev_force_sum = r.pod<double>("revolution sums"), s.rev_gap_sum = r.pod<double>("revolution sums");
  s.rev_steps = r.pod<long long>("revolution sums");
  s.open_due = r.boolean("open_due"), s.reached = r.boolean("reached");
  s.window_rev = r.pod<long long>("window_rev"), s.opened_by = r.pod<int>("opened_by");
  s.t_origin = r.pod<double>("t_origin"), s.screw_omega = r.pod<double>("screw_omega");
  s.screw_phase_offset = r.pod<double>("screw_phase_offset");
  s.fill_granules = r.pod<long long>("fill_granules");
  r.finish();
  return s;
}

struct KeyValue {
  std::string path, canonical, text;
};
std::vector<KeyValue> case_fingerprint(const config::ResolvedCase& c,
                                       bool (*may_change)(const std::string&) = config::restart_may_change) {
  std::vector<KeyValue> v;
  for (const auto& [path, e] : c.entries()) {
    if (may_change(path)) continue;
    std::string canon;
    switch (e.kind) {
      case config::Kind::kQuantity:
      case config::Kind::kNumber:
      case config::Kind::kInteger:
      case config::Kind::kBoolean:
        canon = fmt::format("{:.17g}", e.si);
        break;
      default:
        canon = e.text;
    }
    for (double x : e.si_list) canon += fmt::format(";{:.17g}", x);
    for (const std::string& x : e.text_list) canon += ";" + x;
    v.push_back({path, canon, e.text});
  }
  return v;
}

struct FeedHeader {
  int64_t step = 0;
  double time = 0.0;
  int32_t threads = 0;
  std::vector<KeyValue> fingerprint;
};

void write_header(std::ostream& o, const FeedHeader& h) {
  ckpt::Writer w(o, kFeedMagic, kFeedVersion);
  w.pod(h.step), w.pod(h.time), w.pod(h.threads);
  w.count(h.fingerprint.size());
  for (const KeyValue& k : h.fingerprint) w.str(k.path), w.str(k.canonical), w.str(k.text);
  w.finish("feed checkpoint");
}

FeedHeader read_header(std::istream& in) {
  ckpt::Reader r(in, kFeedMagic, kFeedVersion, "feed checkpoint");
  FeedHeader h;
  h.step = r.pod<int64_t>("step"), h.time = r.pod<double>("time"), h.threads = r.pod<int32_t>("threads");
  const uint64_t n = r.count("case keys");
  for (uint64_t k = 0; k < n; ++k) {  // a corrupted count ends at the end of the data (truncated)
    KeyValue kv;
    kv.path = r.str("case key"), kv.canonical = r.str("case key"), kv.text = r.str("case key");
    h.fingerprint.push_back(std::move(kv));
  }
  r.finish();
  return h;
}

// The first key in which the checkpoint's case and this one differ, as a ConfigError.
void check_same_case(const config::ResolvedCase& c, std::vector<KeyValue> saved,
                     const std::filesystem::path& path, bool warm = false) {
  const std::vector<KeyValue> here =
      case_fingerprint(c, warm ? config::warm_start_may_change : config::restart_may_change);
  if (warm)
    saved.erase(std::remove_if(saved.begin(), saved.end(),
                               [](const KeyValue& k) { return config::warm_start_may_change(k.path); }),
                saved.end());
  const std::string rule =
      warm ? "the same machine as the run of the checkpoint " + path.string() +
                 " (a warm start may change the operating point: screw.speed, outlet.back_pressure, "
                 "outlet.zone_force, the interactions' values, heat, feed_run, output and the keys a restart "
                 "may change; docs/restart.md#warm-start)"
           : "the same case as the run of the checkpoint " + path.string() + " (a restart may change only " +
                 fmt::format("{}", fmt::join(config::kRestartMayChange, ", ")) + ")";
  size_t a = 0, b = 0;
  while (a < saved.size() || b < here.size()) {
    if (b == here.size() || (a < saved.size() && saved[a].path < here[b].path))
      throw ConfigError(c.file(), 0, 0, saved[a].path, "(absent)",
                        fmt::format("{}; it had {} = {}", rule, saved[a].path, saved[a].text));
    if (a == saved.size() || here[b].path < saved[a].path) {
      // a key the case does not state but this build defaults: the checkpoint is from an older build;
      // fine when the default is the behaviour from before the key (config/restart_keys.hpp)
      const bool newer_default = c.entry(here[b].path).defaulted;
      if (newer_default && config::added_with_the_old_behaviour_as_default(here[b].path)) {
        ++b;
        continue;
      }
      throw ConfigError(
          c.file(), 0, 0, here[b].path, here[b].text,
          newer_default
              ? fmt::format("{}; it had no {}: the checkpoint was written by an older build, before "
                            "this key (default {}) existed; continue it with the build that wrote it",
                            rule, here[b].path, here[b].text)
              : fmt::format("{}; it had no {}", rule, here[b].path));
    }
    if (saved[a].canonical != here[b].canonical)
      throw ConfigError(c.file(), 0, 0, here[b].path, here[b].text,
                        fmt::format("{}; it had {} = {}", rule, saved[a].path, saved[a].text));
    ++a, ++b;
  }
}

// A run extended (another feed_run.duration) has other stationarity bins: the torque bins so far are
// re-binned by their midpoints (the mass bins are rebuilt exactly from the outlet log at the end).
void rebin_for_window(FeedState& restored, size_t nbins, double t_measure, double t_end) {
  const double window_len = t_end - t_measure;
  if (restored.binned_until != t_end && restored.measuring) {
    std::vector<double> bt(nbins, 0.0);
    std::vector<long long> bs(nbins, 0);
    const double old_len = restored.binned_until - t_measure;
    for (size_t b = 0; b < nbins; ++b) {
      const double tm = (static_cast<double>(b) + 0.5) / static_cast<double>(nbins) * old_len;
      const size_t nb =
          std::min(nbins - 1, static_cast<size_t>(tm / window_len * static_cast<double>(nbins)));
      bt[nb] += restored.bin_torque[b], bs[nb] += restored.bin_steps[b];
    }
    restored.bin_torque = bt, restored.bin_steps = bs;
  }
  restored.binned_until = t_end;
}

}  // namespace

ConfigError bad_checkpoint(const std::filesystem::path& path, const std::string& why, const char* option) {
  return ConfigError(
      path.string(), 0, 0, option, path.string(),
      "a checkpoint.bin written by `granutherm run` of a feed_run case with this build (" + why + ")");
}

std::filesystem::path feed_checkpoint_path(const std::filesystem::path& out_dir) {
  return out_dir / "checkpoint.bin";
}

io::ResumePoint check_feed_checkpoint(const config::ResolvedCase& c, const std::filesystem::path& path) {
  FeedHeader h;
  try {
    read_checkpoint_file(path, [&](std::istream& in) { h = read_header(in); });
    check_same_case(c, h.fingerprint, path);
  } catch (const dem::CheckpointError& e) {
    throw bad_checkpoint(path, e.what());
  } catch (const io::IoError& e) {
    throw bad_checkpoint(path, e.what());
  }
  // frames are written at the top of a step's iteration, after the checkpoint of that iteration
  return {.step = h.step - 1, .time_s = h.time};
}

void write_feed_checkpoint(const std::filesystem::path& file, const config::ResolvedCase& c,
                           const dem::System& sys, const dem::NormalSampler& sizes,
                           const dem::NormalSampler& places, const FeedState& st, FeedHeat* heat) {
  const FeedHeader h{.step = sys.step_count(),
                     .time = sys.time(),
                     .threads = omp_get_max_threads(),
                     .fingerprint = case_fingerprint(c)};
  write_checkpoint_file(file, [&](std::ostream& o) {
    write_header(o, h);
    sys.save_checkpoint(o);
    sizes.save_checkpoint(o);
    places.save_checkpoint(o);
    write_state(o, st);
    if (heat) heat->save_checkpoint(o);
  });
}

FeedCheckpoint read_feed_checkpoint(const std::filesystem::path& from, const config::ResolvedCase& c,
                                    const dem::System& fresh, const dem::NormalSampler& sizes,
                                    const dem::NormalSampler& places, const FeedState& fresh_state,
                                    double measure_after, double duration, FeedHeat* heat) {
  FeedHeader h;
  FeedCheckpoint k{.sys = std::nullopt, .sizes = sizes, .places = places, .state = {}};
  FeedState& restored = k.state;
  try {
    read_checkpoint_file(from, [&](std::istream& in) {
      h = read_header(in);
      check_same_case(c, h.fingerprint, from);
      k.sys.emplace(fresh);
      k.sys->restore_checkpoint(in);
      k.sizes.restore_checkpoint(in);
      k.places.restore_checkpoint(in);
      restored = read_state(in);
      if (heat) heat->restore_checkpoint(in);
      if (in.peek() != std::char_traits<char>::eof())
        throw dem::CheckpointError("unexpected data after the last part");
    });
  } catch (const dem::CheckpointError& e) {
    throw bad_checkpoint(from, e.what());
  } catch (const io::IoError& e) {
    throw bad_checkpoint(from, e.what());
  }
  const size_t nbins = fresh_state.bin_torque.size();
  if (restored.seg_diss.size() != fresh_state.seg_diss.size() || restored.bin_torque.size() != nbins ||
      restored.bin_steps.size() != nbins || restored.entered.size() != static_cast<size_t>(restored.next_id))
    throw bad_checkpoint(from, "its scenario state does not fit this case");
  rebin_for_window(restored, nbins, restored.t_origin + measure_after, restored.t_origin + duration);
  return k;
}

FeedCheckpoint read_warm_start(const std::filesystem::path& from, const config::ResolvedCase& c,
                               const dem::System& fresh, const dem::NormalSampler& sizes,
                               const dem::NormalSampler& places) {
  FeedHeader h;
  FeedCheckpoint k{.sys = std::nullopt, .sizes = sizes, .places = places, .state = {}};
  try {
    read_checkpoint_file(from, [&](std::istream& in) {
      h = read_header(in);
      check_same_case(c, h.fingerprint, from, true);
      k.sys.emplace(fresh);
      k.sys->restore_checkpoint(in, dem::System::Restore::operating_point);
      k.sizes.restore_checkpoint(in);
      k.places.restore_checkpoint(in);
      k.state = read_state(in);  // a heat part after it is not read: the warm start's heat starts afresh
    });
  } catch (const dem::CheckpointError& e) {
    throw bad_checkpoint(from, e.what(), "--start-from");
  } catch (const io::IoError& e) {
    throw bad_checkpoint(from, e.what(), "--start-from");
  }
  if (k.state.entered.size() != static_cast<size_t>(k.state.next_id))
    throw bad_checkpoint(from, "its scenario state does not fit this case", "--start-from");
  return k;
}

}  // namespace gt::feed
