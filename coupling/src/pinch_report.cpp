// SPDX-License-Identifier: MIT
// summary.json's `pinches` block (pinch_report.hpp).
#include "granutherm/coupling/pinch_report.hpp"

#include <string>

namespace gt::coupling {

namespace {

std::string surface_name(const dem::System& sys, int cls) {
  return cls == 0 ? std::string("granule-granule") : sys.wall(cls - 1).name;
}

double share(double part, double whole) {
  return whole > 0.0 ? part / whole : 0.0;
}

}  // namespace

io::Json pinches_json(const dem::System& sys) {
  const dem::Pinches& p = sys.pinches();
  const double dissipated = sys.ledger().total_dissipated();
  io::Json j = io::Json::object();
  j["above_fraction_of_radius"] = sys.guards().pinch_overlap_fraction;
  j["stop_fraction_of_radius"] = sys.guards().max_overlap_fraction;
  j["contact_steps"] = p.contact_steps();
  j["max_fraction_of_radius"] = p.max_fraction();
  j["dissipated_J"] = p.dissipated();
  j["share_of_dissipation"] = share(p.dissipated(), dissipated);
  const int big = p.largest_class();
  if (big < 0) return j;
  // the largest pinch: when, which granule, against what, where
  const dem::PinchClass& L = p.classes[static_cast<size_t>(big)];
  io::Json largest = io::Json::object();
  largest["surface"] = surface_name(sys, big);
  largest["fraction_of_radius"] = L.max_fraction;
  largest["time_s"] = L.time_s;
  largest["step"] = L.step;
  largest["granule"] = L.granule;
  if (L.partner >= 0) largest["partner_granule"] = L.partner;
  largest["position_m"] = io::Json::Array{L.position.x, L.position.y, L.position.z};
  j["largest"] = largest;
  // by surface (those with pinches), in the System's class order
  io::Json by = io::Json::array();
  for (int c = 0; c < static_cast<int>(p.classes.size()); ++c) {
    const dem::PinchClass& k = p.classes[static_cast<size_t>(c)];
    if (k.contact_steps == 0) continue;
    io::Json s = io::Json::object();
    s["surface"] = surface_name(sys, c);
    s["contact_steps"] = k.contact_steps;
    s["max_fraction_of_radius"] = k.max_fraction;
    s["dissipated_J"] = k.dissipated;
    s["share_of_surface_dissipation"] = share(k.dissipated, sys.ledger().class_dissipated(c));
    by.push_back(s);
  }
  j["by_surface"] = by;
  // along the axis (bins with pinches)
  static constexpr const char* kAxis[3] = {"x", "y", "z"};
  io::Json along = io::Json::array();
  for (int k = 0; k < dem::Pinches::kBins; ++k) {
    if (p.axial[static_cast<size_t>(k)] == 0) continue;
    io::Json b = io::Json::object();
    b[std::string(kAxis[p.axis]) + "_from_m"] = p.bin_lo(k);
    b[std::string(kAxis[p.axis]) + "_to_m"] = p.bin_lo(k + 1);
    b["contact_steps"] = p.axial[static_cast<size_t>(k)];
    along.push_back(b);
  }
  j["along_" + std::string(kAxis[p.axis])] = along;
  return j;
}

}  // namespace gt::coupling
