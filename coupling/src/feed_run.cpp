// SPDX-License-Identifier: MIT
// The feed section (PHYSICS.md §4, seed paper test stand). Lab frame: y up (gravity -y), screw axis z,
// conveying toward +z from the closed end z = 0. The steps:
//   1. materials, granule sizes, time step; the analytic screw and barrel as four DEM walls;
//   2. the hopper: vertical walls on the opening's edges, clipped to outside the bore, and a lid;
//   3. the outlet: the outlet plane z_out = z_end - d_max, one granule diameter before the flight's end (so
//   no
//      granule reaches the flight's end face, whose edges the geometry does not model); the back-pressure
//      zone [z_out - zone_length, z_out), whose granules share the axial force -p A_channel by mass
//      (A_channel: the annulus less the flight); granules whose centre passes z_out leave and are logged;
//   4. the channel starts empty or filled (a loose lattice), the hopper is flood-fed by overlap-free
//      insertion of granules at rest up to the fill level;
//   5. time loop; from `measure_after` on: torque every step, contacts every sample (power by segment,
//      the seed's estimator, barrel normal stress, fill), removed mass for throughput and its
//      stationarity test;
//   6. answers: DESIGN.md §5 keys, the window's energy ledger (a check, never forced to zero), block flow.
// Checkpoints (docs/restart.md): the System, the two samplers and the FeedState (every loop variable) in
// OUT/checkpoint.bin, at the top of an iteration every numerics.checkpoint_interval, at the end and on
// SIGINT/SIGTERM; a restart builds steps 1-3 as a fresh run does, skips the initial fill and the first flood
// feed, restores the three and continues the loop.
#include "granutherm/coupling/feed_run.hpp"

#include <fmt/format.h>

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "granutherm/blockflow/blockflow.hpp"
#include "granutherm/common/error.hpp"
#include "granutherm/coupling/dem_checkpoint.hpp"
#include "granutherm/coupling/dem_from_case.hpp"
#include "granutherm/coupling/feed_from_case.hpp"
#include "granutherm/coupling/feed_heat.hpp"
#include "granutherm/coupling/feed_heat_answers.hpp"
#include "granutherm/coupling/granule_frames.hpp"
#include "granutherm/coupling/power_split.hpp"
#include "granutherm/coupling/signals.hpp"
#include "granutherm/dem/checkpoint_error.hpp"
#include "granutherm/dem/geometry/screw_geometry.hpp"
#include "granutherm/dem/packing.hpp"
#include "granutherm/dem/system.hpp"
#include "granutherm/io/atomic_file.hpp"
#include "granutherm/io/error.hpp"

namespace gt::coupling {

namespace {

constexpr double kPi = std::numbers::pi;

// One granule that left through the outlet.
struct Departure {
  long long id;
  double mass_kg, time_s, x, y, z, entered_s;
  bool prefilled;
  double T_K;  // temperature on leaving (heat), NaN without heat
};

// partner classes of the split: granule, barrel (incl. grooves, hopper rim), root, flight, end plate,
// hopper
enum Cls { kGranule, kBarrel, kRoot, kFlight, kEndPlate, kHopper, kNumCls };

// Everything of the scenario that the DEM checkpoint does not hold and that later steps or the answers
// depend on: the clocks, the feed's ids, the outlet log, the measurement accumulators. A restart
// restores it with the System and the samplers (docs/restart.md); a member added here must be added to
// write_state/read_state (and kFeedVersion bumped).
struct FeedState {
  double next_frame = 0.0, next_series = 0.0, next_sample = 0.0, next_insert = 0.0, next_checkpoint = 0.0;
  long long next_id = 0, prefilled = 0, inserted = 0;
  std::vector<double> entered;  // by id: insertion time, < 0 for granules of the initial fill
  std::vector<Departure> departed;
  long long left_total = 0;
  bool measuring = false;
  dem::EnergyLedger at_start;
  double t_start = 0.0;
  std::vector<std::array<double, kNumCls>> seg_diss;
  // estimator classes: 0 barrel, 1 screw (root + flight), 2 granule; sums over samples of P = mean v mean F X
  std::vector<std::array<double, 3>> seg_est;
  std::vector<double> seg_stress, seg_fill;
  long long samples = 0;
  // torque by stationarity bin, binned for a window ending at binned_until: a run extended on restart
  // re-bins them (the mass bins come from the outlet log at the end)
  std::vector<double> bin_torque;
  std::vector<long long> bin_steps;
  double binned_until = 0.0;
  double torque_sum = 0.0, zone_force_sum = 0.0;
  long long torque_steps = 0;
  double mass_left_window = 0.0;
  double particle_steps = 0.0;  // DEM cost
};
// The ledger is written field by field: a member added to it must be added here too.
static_assert(sizeof(dem::EnergyLedger) == 8 * sizeof(double) + 2 * sizeof(std::vector<double>),
              "EnergyLedger changed: update write_ledger/read_ledger");
static_assert(sizeof(FeedState) == 448, "FeedState changed: update write_state/read_state and kFeedVersion");

// The feed checkpoint file (docs/restart.md): "GTFEEDCK", u32 version, u32 byte-order mark, i64 step,
// f64 time, i32 threads, the case's fingerprint (u64 count, then path, canonical value and user text of
// each key), u64 FNV-1a hash of these bytes; the System's checkpoint; the samplers `sizes` and `places`;
// "FEED", the FeedState, u64 FNV-1a hash of the FEED part. Raw bytes in machine order (doubles bit-exact).
constexpr char kFeedMagic[8] = {'G', 'T', 'F', 'E', 'E', 'D', 'C', 'K'};
constexpr uint32_t kFeedVersion = 2;
constexpr uint32_t kByteOrderMark = 0x01020304u;
constexpr uint64_t kFnvOffset = 0xcbf29ce484222325ULL, kFnvPrime = 0x100000001b3ULL;

class Writer {
 public:
  explicit Writer(std::ostream& o) : o_(o) {}
  void bytes(const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (size_t k = 0; k < n; ++k) h_ = (h_ ^ c[k]) * kFnvPrime;
    o_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
  }
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof v);
  }
  void boolean(bool b) { pod(static_cast<uint8_t>(b ? 1 : 0)); }
  void str(const std::string& v) {
    pod(static_cast<uint64_t>(v.size()));
    bytes(v.data(), v.size());
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    pod(static_cast<uint64_t>(v.size()));
    bytes(v.data(), v.size() * sizeof(T));
  }
  void hash() {  // ends a part: its hash, and a fresh one for the next
    const uint64_t h = h_;
    o_.write(reinterpret_cast<const char*>(&h), sizeof h);
    h_ = kFnvOffset;
  }

 private:
  std::ostream& o_;
  uint64_t h_ = kFnvOffset;
};

class Reader {
 public:
  explicit Reader(std::istream& i) : i_(i) {}
  void bytes(void* p, size_t n, const char* what) {
    i_.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    if (static_cast<size_t>(i_.gcount()) != n)
      throw dem::CheckpointError(std::string("truncated feed checkpoint (at ") + what + ")");
    const auto* c = static_cast<const unsigned char*>(p);
    for (size_t k = 0; k < n; ++k) h_ = (h_ ^ c[k]) * kFnvPrime;
  }
  template <class T>
  T pod(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    bytes(&v, sizeof v, what);
    return v;
  }
  bool boolean(const char* what) {
    const auto b = pod<uint8_t>(what);
    if (b > 1) throw dem::CheckpointError(std::string("corrupted feed checkpoint (bool ") + what + ")");
    return b == 1;
  }
  uint64_t count(const char* what, size_t element) {
    const auto n = pod<uint64_t>(what);
    if (n > (uint64_t{1} << 40) / std::max<size_t>(element, 1))
      throw dem::CheckpointError(std::string("corrupted feed checkpoint (count of ") + what + ")");
    return n;
  }
  std::string str(const char* what) {
    const uint64_t n = count(what, 1);
    std::string v;
    for (uint64_t done = 0; done < n;) {  // in chunks: a corrupted count cannot allocate more than the file
      const uint64_t k = std::min<uint64_t>(n - done, 1 << 16);
      v.resize(done + k);
      bytes(v.data() + done, k, what);
      done += k;
    }
    return v;
  }
  template <class T>
  std::vector<T> vec(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    const uint64_t n = count(what, sizeof(T));
    std::vector<T> v;
    for (uint64_t done = 0; done < n;) {
      const uint64_t k = std::min<uint64_t>(n - done, 1 << 16);
      v.resize(done + k);
      bytes(v.data() + done, k * sizeof(T), what);
      done += k;
    }
    return v;
  }
  void hash(const char* what) {
    const uint64_t want = h_;
    uint64_t got = 0;
    i_.read(reinterpret_cast<char*>(&got), sizeof got);
    if (i_.gcount() != sizeof got)
      throw dem::CheckpointError(std::string("truncated feed checkpoint (checksum of ") + what + ")");
    if (got != want)
      throw dem::CheckpointError(std::string("corrupted feed checkpoint (checksum of ") + what + ")");
    h_ = kFnvOffset;
  }

 private:
  std::istream& i_;
  uint64_t h_ = kFnvOffset;
};

void write_ledger(Writer& w, const dem::EnergyLedger& l) {
  w.pod(l.kinetic), w.pod(l.rotational), w.pod(l.potential), w.pod(l.elastic), w.pod(l.initial_total);
  w.vec(l.dissipated), w.vec(l.wall_work);
  w.pod(l.zone_work), w.pod(l.carried_in), w.pod(l.carried_out);
}
dem::EnergyLedger read_ledger(Reader& r) {
  dem::EnergyLedger l;
  l.kinetic = r.pod<double>("ledger"), l.rotational = r.pod<double>("ledger");
  l.potential = r.pod<double>("ledger"), l.elastic = r.pod<double>("ledger");
  l.initial_total = r.pod<double>("ledger");
  l.dissipated = r.vec<std::array<double, dem::kNumMechanisms>>("ledger.dissipated");
  l.wall_work = r.vec<double>("ledger.wall_work");
  l.zone_work = r.pod<double>("ledger"), l.carried_in = r.pod<double>("ledger");
  l.carried_out = r.pod<double>("ledger");
  return l;
}

void write_state(Writer& w, const FeedState& s) {
  w.bytes("FEED", 4);
  w.pod(s.next_frame), w.pod(s.next_series), w.pod(s.next_sample), w.pod(s.next_insert);
  w.pod(s.next_checkpoint);
  w.pod(s.next_id), w.pod(s.prefilled), w.pod(s.inserted);
  w.vec(s.entered);
  w.pod(static_cast<uint64_t>(s.departed.size()));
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
  w.hash();
}

FeedState read_state(Reader& r) {
  FeedState s;
  char tag[4];
  r.bytes(tag, 4, "FEED tag");
  if (std::memcmp(tag, "FEED", 4) != 0) throw dem::CheckpointError("corrupted feed checkpoint (FEED tag)");
  s.next_frame = r.pod<double>("clocks"), s.next_series = r.pod<double>("clocks");
  s.next_sample = r.pod<double>("clocks"), s.next_insert = r.pod<double>("clocks");
  s.next_checkpoint = r.pod<double>("clocks");
  s.next_id = r.pod<long long>("next_id"), s.prefilled = r.pod<long long>("prefilled");
  s.inserted = r.pod<long long>("inserted");
  s.entered = r.vec<double>("entered");
  const uint64_t nd = r.count("departed", 65);
  for (uint64_t k = 0; k < nd; ++k) {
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
  s.seg_diss = r.vec<std::array<double, kNumCls>>("seg_diss");
  s.seg_est = r.vec<std::array<double, 3>>("seg_est");
  s.seg_stress = r.vec<double>("seg_stress"), s.seg_fill = r.vec<double>("seg_fill");
  s.samples = r.pod<long long>("samples");
  s.bin_torque = r.vec<double>("bin_torque"), s.bin_steps = r.vec<long long>("bin_steps");
  s.binned_until = r.pod<double>("binned_until");
  s.torque_sum = r.pod<double>("torque_sum"), s.zone_force_sum = r.pod<double>("zone_force_sum");
  s.torque_steps = r.pod<long long>("torque_steps"), s.mass_left_window = r.pod<double>("mass_left_window");
  s.particle_steps = r.pod<double>("particle_steps");
  r.hash("FEED");
  return s;
}

// The case's keys that a restart may change: the run's end, how often checkpoints are written, how often
// progress lines are printed. Every other key must be the same as in the checkpoint.
bool restart_may_change(const std::string& path) {
  return path == "feed_run.duration" || path == "numerics.checkpoint_interval" ||
         path == "output.thermo_interval";
}

struct KeyValue {
  std::string path, canonical, text;
};
std::vector<KeyValue> case_fingerprint(const config::ResolvedCase& c) {
  std::vector<KeyValue> v;
  for (const auto& [path, e] : c.entries()) {
    if (restart_may_change(path)) continue;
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

void write_header(Writer& w, const FeedHeader& h) {
  w.bytes(kFeedMagic, sizeof kFeedMagic);
  w.pod(kFeedVersion), w.pod(kByteOrderMark);
  w.pod(h.step), w.pod(h.time), w.pod(h.threads);
  w.pod(static_cast<uint64_t>(h.fingerprint.size()));
  for (const KeyValue& k : h.fingerprint) w.str(k.path), w.str(k.canonical), w.str(k.text);
  w.hash();
}

FeedHeader read_header(Reader& r) {
  char magic[sizeof kFeedMagic];
  r.bytes(magic, sizeof magic, "magic");
  if (std::memcmp(magic, kFeedMagic, sizeof magic) != 0)
    throw dem::CheckpointError("not a feed-section checkpoint (magic GTFEEDCK)");
  const auto version = r.pod<uint32_t>("version");
  if (version != kFeedVersion)
    throw dem::CheckpointError(
        fmt::format("feed checkpoint format version {}, this build reads {}", version, kFeedVersion));
  if (r.pod<uint32_t>("byte-order mark") != kByteOrderMark)
    throw dem::CheckpointError("written on a machine of the other byte order");
  FeedHeader h;
  h.step = r.pod<int64_t>("step"), h.time = r.pod<double>("time"), h.threads = r.pod<int32_t>("threads");
  const uint64_t n = r.count("case keys", 24);
  for (uint64_t k = 0; k < n; ++k) {
    KeyValue kv;
    kv.path = r.str("case key"), kv.canonical = r.str("case key"), kv.text = r.str("case key");
    h.fingerprint.push_back(std::move(kv));
  }
  r.hash("header");
  return h;
}

// The first key in which the checkpoint's case and this one differ, as a ConfigError.
void check_same_case(const config::ResolvedCase& c, const std::vector<KeyValue>& saved,
                     const std::filesystem::path& path) {
  const std::vector<KeyValue> here = case_fingerprint(c);
  const std::string rule = "the same case as the run of the checkpoint " + path.string() +
                           " (a restart may change only feed_run.duration, numerics.checkpoint_interval and "
                           "output.thermo_interval)";
  size_t a = 0, b = 0;
  while (a < saved.size() || b < here.size()) {
    if (b == here.size() || (a < saved.size() && saved[a].path < here[b].path))
      throw ConfigError(c.file(), 0, 0, saved[a].path, "(absent)",
                        fmt::format("{}; it had {} = {}", rule, saved[a].path, saved[a].text));
    if (a == saved.size() || here[b].path < saved[a].path)
      throw ConfigError(c.file(), 0, 0, here[b].path, here[b].text,
                        fmt::format("{}; it had no {}", rule, here[b].path));
    if (saved[a].canonical != here[b].canonical)
      throw ConfigError(c.file(), 0, 0, here[b].path, here[b].text,
                        fmt::format("{}; it had {} = {}", rule, saved[a].path, saved[a].text));
    ++a, ++b;
  }
}

ConfigError bad_checkpoint(const std::filesystem::path& path, const std::string& why) {
  return ConfigError(
      path.string(), 0, 0, "--restart", path.string(),
      "a checkpoint.bin written by `granutherm run` of a feed_run case with this build (" + why + ")");
}

// Mean and its standard error of a binned rate: first half of the bins against the second.
struct Stationarity {
  double mean = 0.0, first = 0.0, second = 0.0, std_error = 0.0;
  bool stationary = false;
};
Stationarity stationarity(const std::vector<double>& bins) {
  Stationarity s;
  const size_t m = bins.size(), h = m / 2;
  if (m < 4) return s;
  for (size_t k = 0; k < m; ++k) s.mean += bins[k] / static_cast<double>(m);
  for (size_t k = 0; k < h; ++k) s.first += bins[k] / static_cast<double>(h);
  for (size_t k = m - h; k < m; ++k) s.second += bins[k] / static_cast<double>(h);
  double var = 0.0;  // scatter about each half's mean
  for (size_t k = 0; k < m; ++k) {
    const double ref = k < h ? s.first : (k >= m - h ? s.second : s.mean);
    var += (bins[k] - ref) * (bins[k] - ref);
  }
  var /= static_cast<double>(std::max<size_t>(m - 2, 1));
  s.std_error = std::sqrt(2.0 * var / static_cast<double>(h));  // of (second - first)
  // a trend within two standard errors of the difference is indistinguishable from noise
  s.stationary = std::abs(s.second - s.first) <= 2.0 * s.std_error;
  return s;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto k = static_cast<size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(k);
  return k + 1 < v.size() ? v[k] * (1 - f) + v[k + 1] * f : v[k];
}

// The barrel bore as a quadrilateral mesh for ParaView (the hopper window left open).
io::StaticMesh barrel_mesh(double R, double z0, double z1, const dem::HopperWindow& w) {
  io::StaticMesh m{.name = "barrel"};
  const int na = 48, nz = std::max(2, static_cast<int>((z1 - z0) / (0.25 * R)));
  for (int k = 0; k <= nz; ++k)
    for (int a = 0; a < na; ++a) {
      const double th = 2 * kPi * a / na, z = z0 + (z1 - z0) * k / nz;
      m.nodes.insert(m.nodes.end(), {R * std::cos(th), R * std::sin(th), z});
    }
  for (int k = 0; k < nz; ++k)
    for (int a = 0; a < na; ++a) {
      const double th = 2 * kPi * (a + 0.5) / na, z = z0 + (z1 - z0) * (k + 0.5) / nz;
      const bool window =
          w.enabled && z > w.z_begin_m && z < w.z_end_m && std::abs(th - 0.5 * kPi) < w.half_angle_rad;
      if (window) continue;
      const int b = (a + 1) % na;
      m.cells.insert(m.cells.end(), {k * na + a, k * na + b, (k + 1) * na + b, (k + 1) * na + a});
    }
  return m;
}

}  // namespace

double feed_run_duration(const config::ResolvedCase& c) {
  return c.si("feed_run.duration");
}

std::filesystem::path feed_checkpoint_path(const std::filesystem::path& out_dir) {
  return out_dir / "checkpoint.bin";
}

io::ResumePoint check_feed_checkpoint(const config::ResolvedCase& c, const std::filesystem::path& path) {
  FeedHeader h;
  try {
    read_checkpoint_file(path, [&](std::istream& in) {
      Reader r(in);
      h = read_header(r);
    });
    check_same_case(c, h.fingerprint, path);
  } catch (const dem::CheckpointError& e) {
    throw bad_checkpoint(path, e.what());
  } catch (const io::IoError& e) {
    throw bad_checkpoint(path, e.what());
  }
  // frames are written at the top of a step's iteration, after the checkpoint of that iteration
  return {.step = h.step - 1, .time_s = h.time};
}

io::Json run_feed_section(const config::ResolvedCase& c, io::RunOutput& out, Progress* progress,
                          StepBudget* budget, const FeedCheckpoints& checkpoints) {
  const bool restarting = !checkpoints.restart_from.empty();
  // no checkpoints with heat yet: the thermal state is not in them (docs/restart.md)
  const bool write_checkpoints = checkpoints.write && !budget && !c.has_section("heat");
  FeedState st;
  // 1. Materials, geometry, granule sizes, time step.
  DemMaterials mats = read_dem_materials(c);
  const int granule_mat = mats.at(c.text("granules.material"));
  const int barrel_mat = mats.at(c.text("barrel.material"));
  const int screw_mat = mats.at(c.text("screw.material"));
  const int end_mat =
      c.has("barrel.end_plate_material") ? mats.at(c.text("barrel.end_plate_material")) : barrel_mat;
  const int hopper_mat = mats.at(c.text("hopper.material"));
  const dem::ContactModel model = read_contact_model(c);
  const FeedGeometry fg = read_feed_geometry(c);
  const dem::ScrewBarrelGeometry geo(fg.screw, fg.grooves, fg.hopper);
  const double d_mean = c.si("granules.diameter");
  const double d_min = d_mean * (1.0 - c.si("granules.diameter_limit"));
  const double d_max = d_mean * (1.0 + c.si("granules.diameter_limit"));
  try {
    geo.check_sphere_radius(0.5 * d_min);
  } catch (const std::invalid_argument& e) {
    c.fail("screw.flight_clearance", e.what());
  }
  const double rho_g = mats.table[granule_mat].density;
  const dem::ScrewDerived derived =
      dem::derived_quantities(fg.screw, rho_g, mats.table[granule_mat].shear_modulus);
  const dem::TimeStepInfo ts =
      dem::compute_time_step(mats.table, {granule_mat}, {barrel_mat, screw_mat, end_mat, hopper_mat},
                             0.5 * d_min, model, c.si("numerics.dem.time_step_fraction"));
  const auto seed = static_cast<uint64_t>(c.integer("numerics.seed"));
  dem::NormalSampler sizes(seed), places(seed ^ 0x9e3779b97f4a7c15ULL);
  const double sd = c.si("granules.diameter_sd") * d_mean;
  auto next_diameter = [&] {
    for (;;) {
      const double x = d_mean + sd * sizes.normal();
      if (x >= d_min && x <= d_max) return x;
    }
  };

  const double Rb = geo.bore_radius(), Rs = geo.root_radius();
  const double z_end = fg.screw.z_end_m, L_open = fg.hopper.z_end_m;
  const double zone_len = c.si("outlet.zone_length");
  const double z_out = z_end - d_max;  // the outlet plane: granules past it leave
  if (!(zone_len < z_out - L_open))
    c.fail("outlet.zone_length",
           fmt::format("must be shorter than the screw after the hopper opening less one granule diameter "
                       "({:g} mm)",
                       (z_out - L_open) * 1e3));
  const double p_back = c.si("outlet.back_pressure");
  const double annulus = derived.channel_area_m2;  // the channel's cross-section (flight subtracted)
  const double groove_depth = fg.grooves.kind == dem::GrooveKind::none ? 0.0 : fg.grooves.depth_m;
  const double hopper_h = c.si("hopper.height"), fill_level = c.si("hopper.fill_level");
  const double half_w = Rb * std::sin(fg.hopper.half_angle_rad);  // half the window's chord

  dem::SystemConfig cfg;
  const double margin = 2.0 * d_max;
  const double Rx = Rb + groove_depth + margin;
  cfg.box.lo = {-Rx, -Rx, -margin};
  cfg.box.hi = {Rx, Rb + hopper_h + margin, z_out + 2.0 * margin};
  cfg.gravity = {0.0, -c.si("gravity"), 0.0};
  cfg.dt = ts.chosen_s;
  cfg.skin = c.si("numerics.dem.neighbor_skin_fraction") * d_min;
  cfg.model = model;
  cfg.max_overlap_fraction = c.si("numerics.dem.max_overlap_fraction");
  dem::System sys(cfg, mats.table);
  const dem::ScrewWalls sw = sys.add_screw_barrel(geo, {barrel_mat, screw_mat, screw_mat, end_mat});
  // Drive torque [N m] in the screw's turning sense: the granules' torque on root and flights, reversed.
  const double turn = geo.omega() < 0.0 ? -1.0 : 1.0;
  auto drive_torque = [&] {
    return -turn * (sys.wall_torque(sw.screw_root, {0, 0, 1}, {0, 0, 0}) +
                    sys.wall_torque(sw.screw_flight, {0, 0, 1}, {0, 0, 0}));
  };

  // 2. Hopper: side walls x = +-half_w, end walls z = 0 and z = L_open, all acting only above the bore;
  // a lid at the hopper's top.
  std::vector<int> hopper_walls;
  auto hopper_wall = [&](dem::Vec3 point, dem::Vec3 normal, const char* name) {
    dem::Wall w = dem::Wall::plane(point, normal, hopper_mat, name);
    w.clip_bore_radius = Rb;
    hopper_walls.push_back(sys.add_wall(w));
  };
  hopper_wall({half_w, 0, 0}, {-1, 0, 0}, "hopper_side_right");
  hopper_wall({-half_w, 0, 0}, {1, 0, 0}, "hopper_side_left");
  hopper_wall({0, 0, 0}, {0, 0, 1}, "hopper_back");
  hopper_wall({0, 0, L_open}, {0, 0, -1}, "hopper_front");
  hopper_walls.push_back(
      sys.add_wall(dem::Wall::plane({0, Rb + hopper_h, 0}, {0, -1, 0}, hopper_mat, "hopper_lid")));

  // 3. Outlet: the back-pressure zone.
  const double zone_volume = annulus * zone_len;
  const double mass_full = c.si("numerics.feed.zone_full_solid_fraction") * rho_g * zone_volume;
  const double release = c.si("numerics.feed.zone_release_speed");
  const double ramp = c.si("numerics.feed.pressure_ramp_time");
  auto set_zone = [&](double t) {
    const double f = ramp > 0.0 ? std::min(1.0, t / ramp) : 1.0;
    sys.set_outlet_zone({.z_begin = z_out - zone_len,
                         .z_end = z_out,
                         .force_z = -f * p_back * annulus,
                         .mass_full = mass_full,
                         .release_speed = release});
  };
  set_zone(0.0);

  // Heat (optional): granule nodes, the barrel's finite-volume model, the screw, thermocouples.
  std::unique_ptr<FeedHeat> heat;
  if (c.has_section("heat")) {
    if (restarting)
      c.fail("heat",
             "restarting a feed run with heat is not supported yet (the thermal state is not in the "
             "checkpoint): run it from the start");
    heat = std::make_unique<FeedHeat>(c, FeedHeatGeometry{.bore_radius = Rb,
                                                          .root_radius = Rs,
                                                          .barrel_length = z_end,
                                                          .outlet_z = z_out,
                                                          .barrel_wall = sw.barrel,
                                                          .root_wall = sw.screw_root,
                                                          .flight_wall = sw.screw_flight});
  }

  // 4. Initial fill: random sequential addition in the channel (no overlap, clear of every wall), up to a
  // solid fraction of 0.45 or until 100 tries per granule have been spent (about 0.3 is reached); a loose
  // start that the pressure compacts.
  long long& next_id = st.next_id;
  std::vector<double>& entered = st.entered;  // by id: insertion time, < 0 for granules of the initial fill
  if (!restarting && c.text("feed_run.initial_fill") == "channel") {
    const double cell = d_max;
    const int ncz = static_cast<int>(std::ceil(z_out / cell)) + 1,
              ncx = static_cast<int>(std::ceil(2 * Rb / cell)) + 1;
    std::vector<std::vector<int>> grid(static_cast<size_t>(ncz * ncx * ncx));
    std::vector<dem::Vec3> pos;
    std::vector<double> rad;
    auto cell_of = [&](const dem::Vec3& x, int& i, int& j, int& k) {
      i = std::clamp(static_cast<int>((x.x + Rb) / cell), 0, ncx - 1);
      j = std::clamp(static_cast<int>((x.y + Rb) / cell), 0, ncx - 1);
      k = std::clamp(static_cast<int>(x.z / cell), 0, ncz - 1);
    };
    double volume = 0.0, target = 0.0;
    target = 0.45 * derived.channel_area_m2 * z_out;
    const double vg = kPi / 6.0 * d_mean * d_mean * d_mean;
    const long long tries = static_cast<long long>(100.0 * target / vg);
    dem::WallContacts wc;
    double r = 0.5 * next_diameter();
    for (long long a = 0; a < tries && volume < target; ++a) {
      const double rho = std::sqrt(Rs * Rs + (Rb * Rb - Rs * Rs) * places.uniform());
      const double th = 2 * kPi * places.uniform();
      const dem::Vec3 x{rho * std::cos(th), rho * std::sin(th), r + (z_out - 2 * r) * places.uniform()};
      if (rho + r > Rb - 0.01 * d_max || rho - r < Rs + 0.01 * d_max) continue;
      int ci, cj, ck;
      cell_of(x, ci, cj, ck);
      bool free = true;
      for (int dk = -1; dk <= 1 && free; ++dk)
        for (int dj = -1; dj <= 1 && free; ++dj)
          for (int di = -1; di <= 1 && free; ++di) {
            const int ii = ci + di, jj = cj + dj, kk = ck + dk;
            if (ii < 0 || jj < 0 || kk < 0 || ii >= ncx || jj >= ncx || kk >= ncz) continue;
            for (int q : grid[static_cast<size_t>((kk * ncx + jj) * ncx + ii)]) {
              const dem::Vec3 d = x - pos[q];
              const double rs = r + rad[q] + 0.01 * d_max;
              if (dot(d, d) < rs * rs) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      wc.clear();
      geo.query({x.x, x.y, x.z}, r, 0.0, wc, 0.02 * d_max);
      if (wc.size > 0) continue;  // too close to the flight or the end plate
      grid[static_cast<size_t>((ck * ncx + cj) * ncx + ci)].push_back(static_cast<int>(pos.size()));
      pos.push_back(x), rad.push_back(r);
      volume += 4.0 / 3.0 * kPi * r * r * r;
      const int i = sys.add_particle(next_id++, granule_mat, r, x);
      if (heat) heat->add_granule(next_id - 1, sys.particles().mass[i], false);
      entered.push_back(-1.0);
      r = 0.5 * next_diameter();
    }
  }
  st.prefilled = next_id;
  const long long& prefilled = st.prefilled;

  // Flood feed: granules at rest in a layer under the fill level, wherever they do not overlap.
  const double y_insert = Rb + fill_level - 0.5 * d_max;
  const double hopper_area = 2.0 * half_w * L_open;
  const int attempts = std::max(8, static_cast<int>(4.0 * hopper_area / (d_max * d_max)));
  long long& inserted = st.inserted;
  auto flood_feed = [&] {
    if (2.0 * half_w < d_max * 1.05 || L_open < d_max * 1.05) return;
    const auto& p = sys.particles();
    std::vector<dem::Vec3> near;  // granules high enough to touch the insertion layer
    std::vector<double> near_r;
    for (size_t i = 0; i < p.size(); ++i)
      if (p.x[i].y > y_insert - 1.5 * d_max) near.push_back(p.x[i]), near_r.push_back(p.radius[i]);
    for (int a = 0; a < attempts; ++a) {
      const double r = 0.5 * next_diameter();
      const double x = -half_w + r + (2.0 * (half_w - r)) * places.uniform();
      const double z = r + (L_open - 2.0 * r) * places.uniform();
      const dem::Vec3 at{x, y_insert, z};
      bool free = true;
      for (size_t k = 0; k < near.size() && free; ++k) {
        const dem::Vec3 d = at - near[k];
        const double rs = r + near_r[k] + 0.01 * d_max;
        free = dot(d, d) >= rs * rs;
      }
      if (!free) continue;
      const int i = sys.add_particle(next_id++, granule_mat, r, at);
      if (heat) heat->add_granule(next_id - 1, sys.particles().mass[i], true);
      entered.push_back(sys.time());
      near.push_back(at), near_r.push_back(r);
      ++inserted;
    }
  };
  if (!restarting) flood_feed();

  out.set_meta("time_step_s", ts.chosen_s);
  out.set_meta("rayleigh_time_step_s", ts.rayleigh_s);
  out.write_static({barrel_mesh(Rb, 0.0, z_end, fg.hopper)});

  // 5. Time loop.
  const double t_end = feed_run_duration(c), t_measure = c.si("feed_run.measure_after");
  const double frame_dt = c.si("output.frame_interval"), series_dt = c.si("output.timeseries_interval");
  const double sample_dt = c.si("numerics.feed.sample_interval");
  const double insert_dt = c.si("numerics.feed.insertion_interval");
  const double omega = geo.omega();
  const int seg_per_lead = static_cast<int>(c.integer("numerics.feed.segments_per_lead"));
  const double seg_len = fg.screw.lead_m / seg_per_lead;
  const int nseg = static_cast<int>(std::ceil(z_out / seg_len - 1e-9));
  const auto nbins = static_cast<size_t>(c.integer("numerics.feed.stationarity_bins"));
  const double window_len = t_end - t_measure;
  auto segment_of = [&](double z) {
    return std::clamp(static_cast<int>(std::floor(z / seg_len)), 0, nseg - 1);
  };
  auto class_of_wall = [&](int w) {
    if (w == sw.barrel) return kBarrel;
    if (w == sw.screw_root) return kRoot;
    if (w == sw.screw_flight) return kFlight;
    if (w == sw.end_plate) return kEndPlate;
    return kHopper;
  };
  st.seg_diss.assign(static_cast<size_t>(nseg), std::array<double, kNumCls>{});
  st.seg_est.assign(static_cast<size_t>(nseg), std::array<double, 3>{});
  st.seg_stress.assign(static_cast<size_t>(nseg), 0.0), st.seg_fill.assign(static_cast<size_t>(nseg), 0.0);
  st.bin_torque.assign(nbins, 0.0), st.bin_steps.assign(nbins, 0);
  st.binned_until = t_end;
  auto& seg_diss = st.seg_diss;
  auto& seg_est = st.seg_est;
  auto& seg_stress = st.seg_stress;
  auto& seg_fill = st.seg_fill;
  long long& samples = st.samples;
  std::vector<double> bin_mass(nbins, 0.0);
  auto& bin_torque = st.bin_torque;
  auto& bin_steps = st.bin_steps;
  auto& departed = st.departed;
  double& torque_sum = st.torque_sum;
  double& zone_force_sum = st.zone_force_sum;
  long long& torque_steps = st.torque_steps;
  bool& measuring = st.measuring;
  dem::EnergyLedger& at_start = st.at_start;
  double& t_start = st.t_start;
  double& mass_left_window = st.mass_left_window;
  long long& left_total = st.left_total;

  // free volume of each segment: the channel (flight subtracted) under the flight, the annulus after it
  std::vector<double> seg_volume(static_cast<size_t>(nseg), 0.0);
  for (int k = 0; k < nseg; ++k)
    seg_volume[k] = derived.channel_area_m2 * (std::min((k + 1) * seg_len, z_out) - k * seg_len);

  // The contacts' dissipation since the last reset by segment and partner; with `estimate` also the seed's
  // estimator, the barrel stress and the fill (one sample).
  auto sample_contacts = [&](bool estimate) {
    const auto& p = sys.particles();
    std::vector<int> index_of(static_cast<size_t>(next_id), -1);
    for (size_t i = 0; i < p.size(); ++i) index_of[p.id[i]] = static_cast<int>(i);
    std::vector<std::array<double, 3>> sv(static_cast<size_t>(nseg), std::array<double, 3>{}),
        sf(static_cast<size_t>(nseg), std::array<double, 3>{});
    std::vector<std::array<long long, 3>> nx(static_cast<size_t>(nseg), std::array<long long, 3>{});
    for (const dem::ContactRecord& r : sys.contacts()) {
      // where: the contact point; for a contact that ended (no point kept) its granule's position
      double z;
      if (r.a >= 0 && !r.ended) {
        z = r.point.z;
      } else {
        const int i = r.id_a >= 0 && r.id_a < next_id ? index_of[r.id_a] : -1;
        z = i >= 0 ? p.x[i].z : z_out;
      }
      const int k = segment_of(z);
      const int cls = r.wall < 0 ? kGranule : class_of_wall(r.wall);
      seg_diss[k][cls] += r.dissipated;
      if (!estimate || r.ended || r.overlap <= 0.0) continue;
      const int e = cls == kGranule ? 2 : cls == kBarrel ? 0 : (cls == kRoot || cls == kFlight) ? 1 : -1;
      if (e >= 0) sv[k][e] += r.sliding_speed, sf[k][e] += r.tangential_force, ++nx[k][e];
      if (cls == kBarrel) seg_stress[k] += std::max(r.normal_force, 0.0) / (2.0 * kPi * Rb * seg_len);
    }
    if (!estimate) return;
    for (int k = 0; k < nseg; ++k)
      for (int e = 0; e < 3; ++e)
        if (nx[k][e] > 0) seg_est[k][e] += sv[k][e] * sf[k][e] / static_cast<double>(nx[k][e]);
    for (size_t i = 0; i < p.size(); ++i)
      if (std::hypot(p.x[i].x, p.x[i].y) < Rb && p.x[i].z < z_out)
        seg_fill[segment_of(p.x[i].z)] +=
            4.0 / 3.0 * kPi * std::pow(p.radius[i], 3) / seg_volume[segment_of(p.x[i].z)];
    ++samples;
  };
  // Every contact's dissipation since the last reset is harvested (segment sums while measuring, heat), then
  // reset: at every sample, and before granules leave (their contacts' share would be lost with them).
  auto harvest = [&](bool estimate) {
    if (measuring) sample_contacts(estimate);
    if (heat) heat->collect(sys);
    sys.reset_contact_dissipation();  // also keeps the record of ended contacts short
  };

  st.next_sample = sample_dt, st.next_insert = insert_dt;
  double next_window = heat ? heat->interval_s() : 0.0;
  const double checkpoint_dt = c.si("numerics.checkpoint_interval");
  st.next_checkpoint = checkpoint_dt;
  double& next_frame = st.next_frame;
  double& next_series = st.next_series;
  double& next_sample = st.next_sample;
  double& next_insert = st.next_insert;
  // DEM cost: particle-steps and wall time of the loop (of the timed steps for a step budget)
  double& particle_steps = st.particle_steps;

  // Checkpoints: the System, the samplers and the FeedState, at the top of an iteration (docs/restart.md).
  const std::filesystem::path checkpoint_file = feed_checkpoint_path(out.directory());
  auto save_checkpoint = [&] {
    const FeedHeader h{.step = sys.step_count(),
                       .time = sys.time(),
                       .threads = omp_get_max_threads(),
                       .fingerprint = case_fingerprint(c)};
    write_checkpoint_file(checkpoint_file, [&](std::ostream& o) {
      Writer w(o);
      write_header(w, h);
      sys.save_checkpoint(o);
      sizes.save_checkpoint(o);
      places.save_checkpoint(o);
      write_state(w, st);
    });
  };
  if (restarting) {
    const std::filesystem::path& from = checkpoints.restart_from;
    FeedHeader h;
    FeedState restored;
    std::optional<dem::System> s;
    dem::NormalSampler sizes2 = sizes, places2 = places;
    try {
      read_checkpoint_file(from, [&](std::istream& in) {
        Reader r(in);
        h = read_header(r);
        check_same_case(c, h.fingerprint, from);
        s.emplace(sys);
        s->restore_checkpoint(in);
        sizes2.restore_checkpoint(in);
        places2.restore_checkpoint(in);
        restored = read_state(r);
        if (in.peek() != std::char_traits<char>::eof())
          throw dem::CheckpointError("unexpected data after the last part");
      });
    } catch (const dem::CheckpointError& e) {
      throw bad_checkpoint(from, e.what());
    } catch (const io::IoError& e) {
      throw bad_checkpoint(from, e.what());
    }
    if (restored.seg_diss.size() != st.seg_diss.size() || restored.bin_torque.size() != nbins ||
        restored.bin_steps.size() != nbins ||
        restored.entered.size() != static_cast<size_t>(restored.next_id))
      throw bad_checkpoint(from, "its scenario state does not fit this case");
    if (h.threads != omp_get_max_threads())
      fmt::print(stderr,
                 "warning: the checkpoint was written with {} threads, this run has {}: the continuation is "
                 "not bit-identical to an uninterrupted run (docs/restart.md)\n",
                 h.threads, omp_get_max_threads());
    // A run extended (another feed_run.duration) has other stationarity bins: the torque bins so far are
    // re-binned by their midpoints (the mass bins are rebuilt exactly from the outlet log at the end).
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
    sys = std::move(*s);
    sizes = sizes2, places = places2;
    st = std::move(restored);
  }
  auto loop_start = std::chrono::steady_clock::now();
  const long long step0 = sys.step_count();
  auto more = [&] {
    if (!budget) return sys.time() < t_end - 0.5 * cfg.dt;
    const long long done = sys.step_count() - step0;
    if (done == budget->warmup) particle_steps = 0.0, loop_start = std::chrono::steady_clock::now();
    return done < budget->warmup + budget->steps;
  };
  while (more()) {
    if (stop_requested()) {
      if (write_checkpoints) save_checkpoint();
      throw Interrupted();
    }
    if (write_checkpoints && checkpoint_dt > 0.0 && sys.step_count() > step0 &&
        sys.time() >= st.next_checkpoint - 0.5 * cfg.dt) {
      while (st.next_checkpoint <= sys.time() + 0.5 * cfg.dt) st.next_checkpoint += checkpoint_dt;
      save_checkpoint();
    }
    if (!measuring && sys.time() >= t_measure - 0.5 * cfg.dt) {
      measuring = true;
      at_start = sys.ledger();
      t_start = sys.time();
      if (heat) {  // a coupling window ends where the measurement starts
        heat->collect(sys);
        heat->advance(sys, false);
        heat->start_measuring();
      }
      sys.reset_contact_dissipation();
      next_sample = sys.time() + sample_dt;
    }
    if (sys.time() >= next_frame - 0.5 * cfg.dt) {
      write_granule_frame(out, sys, heat ? heat->sphere_temperatures(sys) : std::vector<double>{});
      next_frame += frame_dt;
    }
    // Removal and insertion between steps, before the next one, so that the ledger's state (updated by the
    // step) and its carried-in/out terms always describe the same granules.
    // granules past the flight's end leave (logged); every step, so none passes the box's end
    {
      const auto& p = sys.particles();
      const double t = sys.time();
      const double leave_at = z_out;
      const bool leaving =
          std::any_of(p.x.begin(), p.x.end(), [&](const dem::Vec3& x) { return x.z >= leave_at; });
      if (leaving && (measuring || heat)) harvest(false);
      for (size_t i = 0; i < p.size(); ++i) {
        if (!(p.x[i].z >= leave_at)) continue;
        const long long id = p.id[i];
        const double T = heat ? heat->remove_granule(id) : std::numeric_limits<double>::quiet_NaN();
        departed.push_back(
            {id, p.mass[i], t, p.x[i].x, p.x[i].y, p.x[i].z, entered[id], entered[id] < 0.0, T});
        ++left_total;
        if (measuring) mass_left_window += p.mass[i];
        sys.remove_particle_at(static_cast<int>(i));
      }
    }
    if (sys.time() >= next_insert - 0.5 * cfg.dt) {
      flood_feed();
      next_insert += insert_dt;
    }
    particle_steps += static_cast<double>(sys.particles().size());
    sys.step();
    const double t = sys.time();
    if (t <= ramp + cfg.dt) set_zone(t);
    if (measuring) {
      const double m = drive_torque();  // drive torque on the screw
      torque_sum += m, ++torque_steps;
      zone_force_sum += -sys.outlet_zone_force();
      const size_t b = std::min(nbins - 1, static_cast<size_t>((t - t_start) / window_len * nbins));
      bin_torque[b] += m, ++bin_steps[b];
    }
    if (t >= next_sample - 0.5 * cfg.dt) {
      harvest(true);
      // a heat window ends at the first sample at or after its end (whole multiples of the sample interval)
      if (heat && t >= next_window - 0.5 * cfg.dt) {
        heat->advance(sys, measuring);
        while (next_window <= t + 0.5 * cfg.dt) next_window += heat->interval_s();
      }
      next_sample += sample_dt;
    }
    if (t >= next_series - 0.5 * cfg.dt) {
      const auto& l = sys.ledger();
      io::TimeseriesRecord row{
          {"time", t},
          {"granules", static_cast<double>(sys.particles().size())},
          {"granules_left", static_cast<double>(left_total)},
          {"torque_Nm", drive_torque()},
          {"kinetic_J", l.kinetic + l.rotational},
          {"dissipated_J", l.total_dissipated()},
          {"drive_work_J", l.wall_work.at(sw.screw_root) + l.wall_work.at(sw.screw_flight)},
          {"outlet_work_J", -l.zone_work},
          {"ledger_residual_J", l.residual()},
          {"granules_in_outlet_zone", static_cast<double>(sys.spheres_in_outlet_zone())},
          {"outlet_zone_force_N", -sys.outlet_zone_force()},
          {"measuring", measuring ? 1.0 : 0.0}};
      if (heat) append_heat_columns(row, *heat);
      out.append_timeseries(row);
      next_series += series_dt;
    }
    if (progress)
      progress->update(t, fmt::format("{} granules, {} left, torque {:.3g} N m", sys.particles().size(),
                                      left_total, drive_torque()));
  }
  const double loop_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  if (budget) budget->timed_wall_s = loop_wall, budget->particle_steps = particle_steps;
  if (write_checkpoints) save_checkpoint();  // a later run may extend this one (docs/restart.md)
  if (heat) {                                // the last, partial window
    heat->collect(sys);
    sys.reset_contact_dissipation();
    heat->advance(sys, measuring);
  }
  write_granule_frame(out, sys, heat ? heat->sphere_temperatures(sys) : std::vector<double>{});
  // the throughput's stationarity bins, from the outlet log (the granules that left while measuring)
  if (measuring)
    for (const Departure& d : departed)
      if (d.time_s >= t_start)
        bin_mass[std::min(nbins - 1, static_cast<size_t>((d.time_s - t_start) / window_len * nbins))] +=
            d.mass_kg;

  // The outlet log: one row per granule that left (kill-safe: replaced atomically).
  {
    std::string csv = "id,mass_kg,time_s,x_m,y_m,z_m,entered_s,residence_s";
    csv += heat ? ",T_degC\n" : "\n";
    for (const Departure& d : departed) {
      csv += fmt::format("{},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{},{}", d.id, d.mass_kg, d.time_s, d.x, d.y,
                         d.z, d.prefilled ? std::string("") : fmt::format("{:.9g}", d.entered_s),
                         d.prefilled ? std::string("") : fmt::format("{:.9g}", d.time_s - d.entered_s));
      csv += heat ? fmt::format(",{:.6f}\n", d.T_K - 273.15) : "\n";
    }
    io::atomic_write_file(out.directory() / "outlet_granules.csv", csv);
  }

  // 6. Answers over the measurement window.
  const dem::EnergyLedger& e = sys.ledger();
  const double window = measuring ? sys.time() - t_start : 0.0;
  if (!(window > 0.0)) {  // a step budget that ends before the measurement window (bench b2)
    io::Json s = io::Json::object();
    s["simulated_time_s"] = sys.time();
    s["granules_count"] = static_cast<std::int64_t>(sys.particles().size());
    return s;
  }
  auto dwall = [&](int w) { return e.wall_work.at(w) - at_start.wall_work.at(w); };
  double drive = dwall(sw.screw_root) + dwall(sw.screw_flight);
  double other_walls = dwall(sw.barrel) + dwall(sw.end_plate);
  for (int w : hopper_walls) other_walls += dwall(w);
  const double outlet = -(e.zone_work - at_start.zone_work);
  const double dkin = (e.kinetic + e.rotational) - (at_start.kinetic + at_start.rotational);
  const double dpot = e.potential - at_start.potential;
  const double delastic = e.elastic - at_start.elastic;
  const double dissipated = e.total_dissipated() - at_start.total_dissipated();
  const double cin = e.carried_in - at_start.carried_in, cout = e.carried_out - at_start.carried_out;
  const double residual = drive + other_walls - outlet + cin - cout - dkin - dpot - delastic - dissipated;
  const double throughput = mass_left_window / window;  // [kg/s]
  const double torque = torque_steps ? torque_sum / static_cast<double>(torque_steps) : 0.0;
  const double drive_power = drive / window;

  io::Json s = io::Json::object();
  s["screw_speed_rpm"] = std::abs(omega) * 60.0 / (2 * kPi);
  s["back_pressure_bar"] = p_back * 1e-5;
  s["screw_diameter_m"] = fg.screw.diameter_m;
  s["time_step_s"] = ts.chosen_s;
  s["rayleigh_time_step_s"] = ts.rayleigh_s;
  s["time_step_limited_by"] = ts.limited_by;
  s["pi_N"] = derived.pi_n;
  s["simulated_time_s"] = sys.time();
  io::Json granules = io::Json::object();
  granules["count"] = static_cast<std::int64_t>(sys.particles().size());
  granules["inserted"] = static_cast<std::int64_t>(inserted);
  granules["initial_fill"] = static_cast<std::int64_t>(prefilled);
  granules["left"] = static_cast<std::int64_t>(left_total);
  granules["shape"] = "sphere";
  s["granules"] = granules;
  s["throughput_kg_per_h"] = throughput * 3600.0;
  s["torque_Nm"] = torque;
  s["drive_power_W"] = drive_power;
  s["drive_power_from_torque_W"] = torque * std::abs(omega);
  s["specific_drive_power_J_per_g"] = throughput > 0.0 ? drive_power / throughput * 1e-3 : 0.0;
  if (!(throughput > 0.0)) s["specific_drive_power_note"] = "nothing left the outlet in the window";

  io::Json partner = io::Json::object();
  partner["barrel"] = class_power(e, at_start, 1 + sw.barrel, window);
  partner["screw_root"] = class_power(e, at_start, 1 + sw.screw_root, window);
  partner["screw_flight"] = class_power(e, at_start, 1 + sw.screw_flight, window);
  partner["granule"] = class_power(e, at_start, 0, window);
  partner["end_plate"] = class_power(e, at_start, 1 + sw.end_plate, window);
  double hopper_diss = 0.0;
  for (int w : hopper_walls) hopper_diss += class_power(e, at_start, 1 + w, 1.0);
  partner["hopper"] = hopper_diss / window;
  s["power_by_partner_W"] = partner;
  const io::Json mechanism = mechanism_power(e, at_start, window);
  s["power_by_mechanism_W"] = mechanism;
  io::Json est = io::Json::object();
  const double ns = samples ? static_cast<double>(samples) : 1.0;
  double est_sum[3] = {0, 0, 0};
  for (int k = 0; k < nseg; ++k)
    for (int j = 0; j < 3; ++j) est_sum[j] += seg_est[k][j] / ns;
  est["barrel"] = est_sum[0];
  est["screw"] = est_sum[1];
  est["granule"] = est_sum[2];
  s["power_estimator_W"] = est;

  io::Json ledger = ledger_json({.drive_work = drive,
                                 .dissipated = dissipated,
                                 .kinetic_change = dkin,
                                 .potential_change = dpot,
                                 .elastic_stored_change = delastic,
                                 .outlet_work = outlet,
                                 .carried_in = cin,
                                 .carried_out = cout,
                                 .residual = residual,
                                 .scale = std::abs(drive)});
  ledger["other_wall_work"] = other_walls;  // barrel, end plate, hopper are at rest: ~0
  s["energy_ledger_J"] = ledger;

  io::Json feed = io::Json::object();
  feed["window_s"] = window;
  feed["measure_after_s"] = t_start;
  feed["samples"] = static_cast<std::int64_t>(samples);
  const Stationarity st_m = [&] {
    std::vector<double> r(nbins);
    for (size_t b = 0; b < nbins; ++b) r[b] = bin_mass[b] / (window / static_cast<double>(nbins)) * 3600.0;
    return stationarity(r);
  }();
  const Stationarity st_t = [&] {
    std::vector<double> r(nbins);
    for (size_t b = 0; b < nbins; ++b)
      r[b] = bin_steps[b] ? bin_torque[b] / static_cast<double>(bin_steps[b]) : 0.0;
    return stationarity(r);
  }();
  auto stat_json = [](const Stationarity& x) {
    io::Json j = io::Json::object();
    j["first_half"] = x.first;
    j["second_half"] = x.second;
    j["difference_std_error"] = x.std_error;
    j["stationary"] = x.stationary;
    return j;
  };
  feed["throughput_stationarity_kg_per_h"] = stat_json(st_m);
  feed["torque_stationarity_Nm"] = stat_json(st_t);
  feed["outlet_zone_force_set_N"] = p_back * annulus;
  feed["outlet_zone_force_mean_N"] = torque_steps ? zone_force_sum / static_cast<double>(torque_steps) : 0.0;
  feed["annulus_area_m2"] = annulus;
  feed["helix_angle_barrel_deg"] = derived.helix_angle_barrel_rad * 180.0 / kPi;
  feed["helix_angle_mean_deg"] = derived.helix_angle_mean_rad * 180.0 / kPi;
  feed["dem_particle_steps"] = particle_steps;
  feed["dem_particle_steps_per_s"] = loop_wall > 0.0 ? particle_steps / loop_wall : 0.0;
  feed["screw_missed_contacts"] = static_cast<std::int64_t>(sys.screw_missed_contacts());
  {
    std::vector<double> rt;
    for (const Departure& d : departed)
      if (!d.prefilled) rt.push_back(d.time_s - d.entered_s);
    io::Json r = io::Json::object();
    r["granules"] = static_cast<std::int64_t>(rt.size());
    r["note"] = "granules inserted by the hopper during the run (the initial fill is left out)";
    if (!rt.empty()) {
      double mean = 0.0;
      for (double x : rt) mean += x / static_cast<double>(rt.size());
      r["mean_s"] = mean;
      r["p10_s"] = quantile(rt, 0.1);
      r["p50_s"] = quantile(rt, 0.5);
      r["p90_s"] = quantile(rt, 0.9);
    }
    feed["residence_time"] = r;
  }
  io::Json segs = io::Json::array();
  for (int k = 0; k < nseg; ++k) {
    io::Json g = io::Json::object();
    g["z_begin_m"] = k * seg_len;
    g["z_end_m"] = std::min((k + 1) * seg_len, z_out);
    io::Json d = io::Json::object();
    const char* names[kNumCls] = {"granule", "barrel", "screw_root", "screw_flight", "end_plate", "hopper"};
    for (int j = 0; j < kNumCls; ++j) d[names[j]] = seg_diss[k][j] / window;
    g["power_by_partner_W"] = d;
    io::Json es = io::Json::object();
    es["barrel"] = seg_est[k][0] / ns;
    es["screw"] = seg_est[k][1] / ns;
    es["granule"] = seg_est[k][2] / ns;
    g["power_estimator_W"] = es;
    g["barrel_normal_stress_Pa"] = seg_stress[k] / ns;
    g["solid_fraction"] = seg_fill[k] / ns;
    segs.push_back(g);
  }
  feed["segments"] = segs;
  s["feed_section"] = feed;

  if (c.has_section("block_flow")) {
    namespace bf = coupling::blockflow;
    const bf::PlugModel m = read_plug_model(c);
    const double p_in = c.si("block_flow.intake_pressure");
    const bf::StallCheck chk = bf::stall_check(m, p_in, p_back, fg.conveying_length_m);
    io::Json b = io::Json::object();
    b["can_build_pressure"] = chk.can_build;
    b["message"] = chk.message;
    if (chk.can_build) {
      const bf::PowerSplit pw = bf::power(m, p_in, p_back, fg.conveying_length_m);
      b["throughput_kg_per_h"] = pw.mass_flow_kg_s * 3600.0;
      b["drive_power_W"] = pw.drive_w;
      b["barrel_W"] = pw.barrel_w;
      b["screw_W"] = pw.screw_w;
      b["pressure_W"] = pw.press_w;
      b["torque_Nm"] = pw.torque_nm;
      b["specific_drive_power_J_per_g"] = pw.specific_energy_j_kg * 1e-3;
    }
    s["block_flow"] = b;
  }
  if (heat) {
    FeedRunFacts f{.window_s = window,
                   .mass_flow_kg_s = throughput,
                   .drive_power_W = drive_power,
                   .outlet_work_W = outlet / window,
                   .dem_dissipated_J = e.total_dissipated(),
                   .outlet = {}};
    for (const Departure& d : departed)
      if (d.time_s >= t_start) f.outlet.push_back({.mass = d.mass_kg, .T = d.T_K});
    add_heat_answers(s, c, *heat, f, out.directory());
  }
  return s;
}

}  // namespace gt::coupling
