// SPDX-License-Identifier: MIT
// Time integration of a ThermalNetwork with SUNDIALS CVODES: BDF + Newton, the node enthalpies as
// states, the boundary/coolant/diagnostic heat flows as CVODES quadratures (energy accounting).
//
// Linear solvers:
//   SpgmrBlock (default, fast): SPGMR, left-preconditioned by P = I - gamma J_block, where J_block is
//     the exact Jacobian of every static edge (barrel mesh, granule shells, cooling, screw) plus the
//     diagonal of the contact edges; P is factored with KLU. Its pattern does not depend on the
//     contact graph, so contacts can change every window at no symbolic cost.
//   Klu (reference): KLU on the whole Jacobian; its pattern is rebuilt when the contact list changes.
// Windows: advance(t) sets a new stop time and continues (no re-initialisation); values of
// conductances, sources and coolant flows may change between windows. Adding or removing nodes or
// static edges rebuilds the solver; set_temperature re-initialises it (BDF restarts at order 1).
// Every SUNDIALS return code is checked: failures throw gt::SimulationError naming the function
// and the flag.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "granutherm/thermal/network.hpp"

namespace gt::thermal {

enum class LinearSolverKind { SpgmrBlock, Klu };

struct IntegratorOptions {
  LinearSolverKind solver = LinearSolverKind::SpgmrBlock;
  double rtol = 1e-6;
  double atol_K = 1e-6;       ///< absolute tolerance per node, in kelvin (scaled by C_k to joules)
  double quad_rtol = 1e-6;    ///< energy quadratures
  double quad_atol_J = 1e-6;  ///< [J]
  bool quad_error_control = true;
  long max_steps = 50000;  ///< per advance() call
  double max_step = 0.0;   ///< [s], 0 = no limit
  int max_order = 5;
  /// Error-test / Newton failures allowed per step (CVODE defaults 7 / 10). A source or conductance
  /// change between windows is a discontinuity the BDF history has not seen; with tight tolerances
  /// the first step after it may need more than 7 step-size cuts.
  int max_err_test_fails = 20;
  /// CVodeReInit at the start of every window (BDF restarts at order 1). Off by default: windows
  /// continue the BDF history. Measured (tests, docs/thermal.md): continuing across windows whose
  /// sources/conductances jump costs accuracy of order 1e-4 K after 30 jumps at rtol 1e-8; in
  /// coupled runs the time-averaged conductances change little per window.
  bool reinit_each_window = false;
  int max_conv_fails = 20;
  int krylov_dim = 10;    ///< SPGMR max Krylov dimension
  double eps_lin = 0.05;  ///< CVODE linear-solve tolerance factor
  /// KLU fill-reducing ordering: 0 AMD (default: the network Jacobian has a symmetric pattern),
  /// 1 COLAMD (SUNDIALS' default), 2 natural.
  int klu_ordering = 0;
};

/// CVODE statistics, cumulative over the integrator's life (re-inits included).
struct IntegratorStats {
  long steps = 0, rhs_evals = 0, lin_setups = 0, err_test_fails = 0, nonlin_iters = 0, nonlin_conv_fails = 0;
  long jac_evals = 0, lin_iters = 0, lin_conv_fails = 0, prec_evals = 0, prec_solves = 0, quad_rhs_evals = 0;
  int last_order = 0;
  double last_step = 0.0;
  long reinits = 0, rebuilds = 0, pattern_rebuilds = 0;
  std::string to_string() const;
};

class ThermalIntegrator {
 public:
  /// Takes the network's current temperatures as the initial state at t0 and starts its ledger.
  ThermalIntegrator(ThermalNetwork& network, double t0, IntegratorOptions options = {});
  ~ThermalIntegrator();
  ThermalIntegrator(const ThermalIntegrator&) = delete;
  ThermalIntegrator& operator=(const ThermalIntegrator&) = delete;

  /// Integrates to t_target (one coupling window), then writes the state back into the network.
  void advance(double t_target);
  double time() const { return t_; }
  IntegratorStats stats() const;
  /// Stored-energy change and every term since t0; residual = dE - sum(terms in balance).
  EnergyAccount energy_account();
  /// The energy terms' current rates [W] (watts filled, joules as in energy_account).
  const IntegratorOptions& options() const { return opt_; }
  /// Checkpoint (feed runs with heat): the time, the energy account so far (every quadrature integrated,
  /// the current CVODE instance's included; the sources' energy; the initial stored energy) and the
  /// statistics. The network writes its own part. After restore_checkpoint, on an integrator of the same
  /// case whose network was restored from the same checkpoint, the next advance builds a fresh CVODE
  /// instance from the network's state. With reinit_each_window the uninterrupted run re-initialises there
  /// too, so the continuation is bit-identical; without it the BDF history is lost (not bit-identical).
  void save_checkpoint(ckpt::Writer& w);
  void restore_checkpoint(ckpt::Reader& r);
  ThermalNetwork& network() { return net_; }

  struct Impl;  // SUNDIALS objects (RAII) and callbacks

 private:
  void build();
  void sync();
  void harvest_quadratures();

  ThermalNetwork& net_;
  IntegratorOptions opt_;
  double t_ = 0.0, t0_ = 0.0;
  double E0_ = 0.0;
  std::unique_ptr<Impl> impl_;
  std::uint64_t structure_seen_ = 0, state_seen_ = 0, contact_seen_ = 0;
  std::map<std::string, double> quad_done_;  // integrated by earlier CVODE instances, by term name
  std::vector<double> source_energy_;        // per source account [J]
  IntegratorStats base_stats_;
};

}  // namespace gt::thermal
