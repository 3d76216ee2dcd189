// SPDX-License-Identifier: MIT
// The summary's `stationarity` block and the answers' standard errors (feed/answers.hpp,
// feed/stationarity.hpp): the verdict over the whole revolutions of the measurement window, with every
// criterion, and each revolution's record.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "granutherm/feed/answers.hpp"

namespace gt::feed {

namespace {

io::Json criteria_json(const std::vector<Criterion>& criteria) {
  io::Json list = io::Json::array();
  for (const Criterion& k : criteria) {
    io::Json j = io::Json::object();
    j["name"] = k.name;
    j["value"] = std::isfinite(k.value) ? io::Json(k.value) : io::Json("inf");
    j["limit"] = std::isfinite(k.limit) ? io::Json(k.limit) : io::Json("inf");
    j["pass"] = k.pass;
    j["meaning"] = k.meaning;
    list.push_back(j);
  }
  return list;
}

const char* opened_by(int why) {
  switch (why) {
    case kOpenedSteady:
      return "steady: the revolutions before it passed the mass balance and the trend tests";
    case kOpenedAtLimit:
      return "the limit: too little time was left to wait for a steady state";
    default:
      return "measure_after";
  }
}

io::Json revolutions_json(const std::vector<Revolution>& revs) {
  io::Json list = io::Json::array();
  for (const Revolution& r : revs) {
    io::Json j = io::Json::object();
    j["t_end_s"] = r.t_end;
    j["throughput_kg_per_h"] = r.throughput() * 3600.0;
    j["torque_Nm"] = r.torque;
    j["drive_power_W"] = r.drive_power();
    j["holdup_kg"] = r.holdup_end;
    j["outlet_force_N"] = r.outlet_force;
    j["plate_opening_mm"] = r.plate_opening * 1e3;
    list.push_back(j);
  }
  return list;
}

// a standard error as a summary value: absent when the window has too few revolutions
void put_error(io::Json& s, const char* key, double se) {
  if (std::isfinite(se)) s[key] = se;
}

}  // namespace

StationarityVerdict window_verdict(const FeedAnswerSetup& setup, const FeedState& st) {
  const size_t first = st.window_rev < 0 ? st.revolutions.size() : static_cast<size_t>(st.window_rev);
  return judge(st.revolutions, first, st.revolutions.size(), setup.criteria, setup.plate_wall >= 0);
}

void add_stationarity(io::Json& s, const FeedAnswerSetup& setup, const FeedState& st) {
  const StationarityVerdict v = window_verdict(setup, st);
  const bool enough = v.revolutions >= setup.criteria.revolutions;
  io::Json b = io::Json::object();
  b["until"] = setup.until_stationary ? "stationary" : "duration";
  b["steady"] = enough && v.steady;
  b["precise"] = enough && v.precise;
  b["stationary"] = enough && v.steady && v.precise;
  b["ended_by"] = setup.until_stationary ? (st.reached ? "stationary" : "limit") : "duration";
  b["limit_s"] = setup.limit_s;
  b["window_opened_by"] = opened_by(st.opened_by);
  b["revolution_s"] = setup.revolution_s;
  b["revolutions_in_window"] = static_cast<std::int64_t>(v.revolutions);
  b["revolutions_needed"] = static_cast<std::int64_t>(setup.criteria.revolutions);
  if (v.revolutions > 0) b["judged_from_s"] = v.t_start, b["judged_to_s"] = v.t_end;
  b["criteria"] = criteria_json(v.criteria);
  const auto w = static_cast<size_t>(setup.criteria.revolutions);
  if (st.window_rev >= 0 && static_cast<size_t>(st.window_rev) >= w) {  // the moving window it opened after
    const StationarityVerdict before =
        judge(st.revolutions, static_cast<size_t>(st.window_rev) - w, static_cast<size_t>(st.window_rev),
              setup.criteria, setup.plate_wall >= 0);
    io::Json bw = io::Json::object();
    bw["steady"] = before.steady;
    bw["from_s"] = before.t_start, bw["to_s"] = before.t_end;
    bw["criteria"] = criteria_json(before.criteria);
    b["before_window"] = bw;
  }
  b["revolutions"] = revolutions_json(st.revolutions);
  s["stationarity"] = b;
  put_error(s, "throughput_std_error_kg_per_h", v.throughput.std_error * 3600.0);
  put_error(s, "torque_std_error_Nm", v.torque.std_error);
  put_error(s, "drive_power_std_error_W", v.drive_power.std_error);
  if (v.throughput.mean > 0.0)
    put_error(s, "specific_drive_power_std_error_J_per_g", v.specific_drive_power.std_error * 1e-3);
}

}  // namespace gt::feed
