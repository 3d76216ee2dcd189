// SPDX-License-Identifier: MIT
// ThermalNetwork::save_checkpoint / restore_checkpoint: every member that later windows depend on, as raw
// bytes (common/checkpoint_io.hpp), so that a feed run with heat continues bit-identically after a restart.
// The curves (and the materials' cache) come from the case: the restoring network was built for it.
#include <string>
#include <utility>
#include <vector>

#include "granutherm/common/checkpoint_io.hpp"
#include "granutherm/thermal/network.hpp"

namespace gt::thermal {

namespace {

// a member added to ThermalNetwork must be added to save_checkpoint/restore_checkpoint below
static_assert(sizeof(ThermalNetwork) == 696, "ThermalNetwork changed: update its checkpoint");

template <class T>
void write_edges(ckpt::Writer& w, const T& e) {
  w.vec(e.a), w.vec(e.b), w.vec(e.G), w.vec(e.group);
}
template <class T>
void read_edges(ckpt::Reader& r, T& e, const char* what) {
  r.vec(e.a, what), r.vec(e.b, what, e.a.size()), r.vec(e.G, what, e.a.size());
  r.vec(e.group, what, e.a.size());
}
void write_strings(ckpt::Writer& w, const std::vector<std::string>& v) {
  w.count(v.size());
  for (const auto& s : v) w.str(s);
}
std::vector<std::string> read_strings(ckpt::Reader& r, const char* what) {
  const uint64_t n = r.count(what);
  if (n > (1u << 20)) r.fail(std::string("corrupted data: count of ") + what);
  std::vector<std::string> v;
  for (uint64_t k = 0; k < n; ++k) v.push_back(r.str(what));
  return v;
}

}  // namespace

void ThermalNetwork::save_checkpoint(ckpt::Writer& w) const {
  w.tag("TNET");
  w.pod(T_ref_);
  w.count(curves_.size());
  w.vec(kind_), w.vec(mass_), w.vec(H_), w.vec(T_), w.vec(source_), w.vec(flux_), w.vec(curve_);
  w.vec(state_of_node_), w.vec(node_of_state_), w.vec(fixed_nodes_);
  write_strings(w, fixed_names_);
  write_edges(w, static_), write_edges(w, dynamic_);
  w.count(chains_.size());
  for (const Chain& c : chains_) w.vec(c.cells), w.pod(c.mdot), w.pod(c.curve), w.pod(c.T_in), w.str(c.name);
  write_strings(w, group_names_);
  write_strings(w, account_names_);
  w.vec(account_power_);
  w.count(source_entries_.size());
  for (const auto& e : source_entries_) {  // (node, W) pairs as two arrays: std::pair is no raw-byte type
    std::vector<NodeId> ids;
    std::vector<double> watts;
    for (const auto& [id, W] : e) ids.push_back(id), watts.push_back(W);
    w.vec(ids), w.vec(watts);
  }
  w.boolean(sources_dirty_);
  w.pod(carried_in_), w.pod(carried_out_), w.pod(resets_);
  w.boolean(ledger_started_), w.boolean(removed_pending_);
  w.pod(structure_version_), w.pod(state_version_), w.pod(contact_version_);
}

void ThermalNetwork::restore_checkpoint(ckpt::Reader& r) {
  ThermalNetwork n(*this);  // read into a copy: *this stays unchanged if the checkpoint is bad
  r.tag("TNET");
  if (r.pod<double>("thermal T_ref") != T_ref_) r.fail("the thermal network's reference temperature differs");
  if (r.count("thermal curves") != curves_.size())
    r.fail("the thermal network has another set of heat-capacity curves (a different case)");
  r.vec(n.kind_, "thermal nodes");
  const size_t nodes = n.kind_.size();
  for (Kind k : n.kind_)
    if (k != Kind::State && k != Kind::Fixed && k != Kind::Removed)
      r.fail("corrupted data: thermal node kind");
  r.vec(n.mass_, "thermal masses", nodes), r.vec(n.H_, "thermal enthalpies", nodes);
  r.vec(n.T_, "thermal temperatures", nodes), r.vec(n.source_, "thermal sources", nodes);
  r.vec(n.flux_, "thermal fluxes", nodes), r.vec(n.curve_, "thermal curves of nodes", nodes);
  for (int c : n.curve_)
    if (c < 0 || static_cast<size_t>(c) >= curves_.size()) r.fail("corrupted data: a node's curve index");
  r.vec(n.state_of_node_, "thermal state map"), r.vec(n.node_of_state_, "thermal state map");
  r.vec(n.fixed_nodes_, "thermal fixed nodes");
  n.fixed_names_ = read_strings(r, "thermal fixed-node names");
  read_edges(r, n.static_, "thermal static edges");
  read_edges(r, n.dynamic_, "thermal contact edges");
  auto valid = [&](NodeId id) { return id >= 0 && static_cast<size_t>(id) < nodes; };
  for (const EdgeList* e : {&n.static_, &n.dynamic_})
    for (size_t k = 0; k < e->a.size(); ++k)
      if (!valid(e->a[k]) || !valid(e->b[k])) r.fail("corrupted data: an edge's node");
  const uint64_t nc = r.count("thermal chains");
  if (nc > (1u << 20)) r.fail("corrupted data: count of thermal chains");
  n.chains_.clear();
  for (uint64_t k = 0; k < nc; ++k) {
    Chain c;
    r.vec(c.cells, "thermal chain cells");
    c.mdot = r.pod<double>("thermal chain"), c.curve = r.pod<int>("thermal chain");
    c.T_in = r.pod<double>("thermal chain"), c.name = r.str("thermal chain");
    for (NodeId id : c.cells)
      if (!valid(id)) r.fail("corrupted data: a chain's cell");
    n.chains_.push_back(std::move(c));
  }
  n.group_names_ = read_strings(r, "thermal flow groups");
  n.account_names_ = read_strings(r, "thermal source accounts");
  r.vec(n.account_power_, "thermal account power", n.account_names_.size());
  const uint64_t ns = r.count("thermal source entries");
  if (ns != n.account_names_.size()) r.fail("corrupted data: thermal source entries");
  n.source_entries_.assign(static_cast<size_t>(ns), {});
  for (auto& e : n.source_entries_) {
    std::vector<NodeId> ids;
    std::vector<double> watts;
    r.vec(ids, "thermal source entries"), r.vec(watts, "thermal source entries", ids.size());
    for (size_t k = 0; k < ids.size(); ++k) {
      if (!valid(ids[k])) r.fail("corrupted data: a source's node");
      e.emplace_back(ids[k], watts[k]);
    }
  }
  n.sources_dirty_ = r.boolean("thermal sources dirty");
  n.carried_in_ = r.pod<double>("thermal ledger"), n.carried_out_ = r.pod<double>("thermal ledger");
  n.resets_ = r.pod<double>("thermal ledger");
  n.ledger_started_ = r.boolean("thermal ledger"), n.removed_pending_ = r.boolean("thermal ledger");
  n.structure_version_ = r.pod<std::uint64_t>("thermal versions");
  n.state_version_ = r.pod<std::uint64_t>("thermal versions");
  n.contact_version_ = r.pod<std::uint64_t>("thermal versions");
  *this = std::move(n);
}

}  // namespace gt::thermal
