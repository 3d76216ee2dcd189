// SPDX-License-Identifier: MIT
// ThermalIntegrator: CVODES BDF with KLU or block-preconditioned SPGMR (integrator.hpp).
#include "granutherm/thermal/integrator.hpp"

#include "granutherm/common/checkpoint_io.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <sstream>

#include "granutherm/common/error.hpp"
#include "sundials_compat.hpp"

namespace gt::thermal {

namespace {

/// CVodeGetReturnFlagName returns a malloc'ed string.
std::string flag_name(int flag) {
  char* p = CVodeGetReturnFlagName(flag);
  std::string s = p ? p : "?";
  std::free(p);
  return s;
}

void check(int flag, const char* fn) {
  if (flag < 0) {
    Diagnosis d;
    d.cause = std::string("SUNDIALS ") + fn + " returned flag " + std::to_string(flag);
    if (std::string(fn) == "CVode")
      d.hint =
          "CVODE " + flag_name(flag) + "; check for huge conductances or sources, or loosen thermal.rtol";
    throw SimulationError(d);
  }
}
template <class T>
T* check_ptr(T* p, const char* fn) {
  if (p == nullptr) throw SimulationError(std::string("SUNDIALS ") + fn + " returned NULL");
  return p;
}

struct CtxDeleter {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct NVecDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct LSDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct CvDeleter {
  void operator()(void* cv) const { CVodeFree(&cv); }
};

using CtxPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, CtxDeleter>;
using NVecPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVecDeleter>;
using MatPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatDeleter>;
using LSPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LSDeleter>;
using CvPtr = std::unique_ptr<void, CvDeleter>;

/// Compressed-sparse-column pattern from (row, col) slots; pos[slot] = index in the data array.
struct CscPattern {
  std::int64_t n = 0;
  std::vector<std::int64_t> colptr, rowind, pos;
  void build(std::int64_t n_, const std::vector<std::int64_t>& rows, const std::vector<std::int64_t>& cols) {
    n = n_;
    const std::size_t ns = rows.size();
    std::vector<std::int64_t> key(ns);
    for (std::size_t i = 0; i < ns; ++i) key[i] = cols[i] * n + rows[i];
    std::vector<std::int64_t> uniq = key;
    std::sort(uniq.begin(), uniq.end());
    uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
    colptr.assign(static_cast<std::size_t>(n) + 1, 0);
    rowind.resize(uniq.size());
    for (std::size_t k = 0; k < uniq.size(); ++k) {
      rowind[k] = uniq[k] % n;
      ++colptr[static_cast<std::size_t>(uniq[k] / n) + 1];
    }
    for (std::size_t c = 0; c < static_cast<std::size_t>(n); ++c) colptr[c + 1] += colptr[c];
    pos.resize(ns);
    for (std::size_t i = 0; i < ns; ++i)
      pos[i] = std::lower_bound(uniq.begin(), uniq.end(), key[i]) - uniq.begin();
  }
  std::int64_t nnz() const { return static_cast<std::int64_t>(rowind.size()); }
  /// Copy the pattern into A (reallocating when it is too small) and zero the data.
  void write_pattern(SUNMatrix A) const {
    if (SUNSparseMatrix_NNZ(A) < nnz())
      check(SUNSparseMatrix_Reallocate(A, nnz()), "SUNSparseMatrix_Reallocate");
    sunindextype* cp = SUNSparseMatrix_IndexPointers(A);
    sunindextype* ri = SUNSparseMatrix_IndexValues(A);
    sunrealtype* d = SUNSparseMatrix_Data(A);
    std::copy(colptr.begin(), colptr.end(), cp);
    std::copy(rowind.begin(), rowind.end(), ri);
    std::fill(d, d + SUNSparseMatrix_NNZ(A), 0.0);
  }
};

}  // namespace

struct ThermalIntegrator::Impl {
  ThermalIntegrator* self = nullptr;
  CtxPtr ctx;
  NVecPtr y, yQ, abstol;
  CvPtr cv;
  MatPtr A;      // KLU: full Jacobian; SPGMR: the preconditioner matrix P
  LSPtr ls;      // the CVODE linear solver (KLU or SPGMR)
  LSPtr pre_ls;  // SPGMR: KLU on P
  NVecPtr pre_tmp;
  CscPattern pattern;
  std::vector<std::int64_t> rows, cols;
  std::vector<double> vals, diag;
  std::size_t nq = 0;
  // CVode has stepped since the instance was created or re-initialised: only then may CVodeGetQuad be
  // called (its output time is undefined before the first step)
  bool advanced = false;
  std::vector<std::string> term_names;  // quadrature names at CVodeQuadInit
  bool pattern_dirty = false;

  ~Impl() {
    // Order matters (STYLE.md B.2): CVODE memory, solvers, matrices, vectors, then the context.
    cv.reset();
    pre_ls.reset();
    ls.reset();
    A.reset();
    pre_tmp.reset();
    abstol.reset();
    yQ.reset();
    y.reset();
    ctx.reset();
  }

  void fill(SUNMatrix M, const double* H, bool contact_offdiag, double scale, bool add_identity) {
    ThermalNetwork& net = self->net_;
    net.jacobian_values(H, contact_offdiag, vals);
    pattern.write_pattern(M);
    sunrealtype* d = SUNSparseMatrix_Data(M);
    for (std::size_t i = 0; i < vals.size(); ++i) d[pattern.pos[i]] += scale * vals[i];
    if (!contact_offdiag) {
      diag.assign(net.state_size(), 0.0);
      net.contact_jacobian_diagonal(diag.data());
      for (std::size_t s = 0; s < net.state_size(); ++s) d[pattern.pos[s]] += scale * diag[s];
    }
    if (add_identity)
      for (std::size_t s = 0; s < net.state_size(); ++s) d[pattern.pos[s]] += 1.0;
  }

  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* ud) {
    auto* impl = static_cast<Impl*>(ud);
    try {
      impl->self->net_.rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    } catch (...) {
      return -1;
    }
    return 0;
  }
  static int quad(sunrealtype, N_Vector y, N_Vector qdot, void* ud) {
    auto* impl = static_cast<Impl*>(ud);
    try {
      impl->self->net_.quadrature_rates(N_VGetArrayPointer(y), N_VGetArrayPointer(qdot));
    } catch (...) {
      return -1;
    }
    return 0;
  }
  static int jac(sunrealtype, N_Vector y, N_Vector, SUNMatrix J, void* ud, N_Vector, N_Vector, N_Vector) {
    auto* impl = static_cast<Impl*>(ud);
    try {
      impl->fill(J, N_VGetArrayPointer(y), true, 1.0, false);
    } catch (...) {
      return -1;
    }
    return 0;
  }
  static int psetup(sunrealtype, N_Vector y, N_Vector, sunbooleantype, sunbooleantype* jcur,
                    sunrealtype gamma, void* ud) {
    auto* impl = static_cast<Impl*>(ud);
    try {
      impl->fill(impl->A.get(), N_VGetArrayPointer(y), false, -gamma, true);
      if (SUNLinSolSetup(impl->pre_ls.get(), impl->A.get()) != 0) return 1;  // recoverable
    } catch (...) {
      return -1;
    }
    *jcur = SUNTRUE;
    return 0;
  }
  static int psolve(sunrealtype, N_Vector, N_Vector, N_Vector r, N_Vector z, sunrealtype, sunrealtype, int,
                    void* ud) {
    auto* impl = static_cast<Impl*>(ud);
    const int flag = SUNLinSolSolve(impl->pre_ls.get(), impl->A.get(), z, r, 0.0);
    return flag == 0 ? 0 : 1;
  }
};

std::string IntegratorStats::to_string() const {
  std::ostringstream o;
  o << "CVODES BDF: steps " << steps << ", rhs evals " << rhs_evals << ", lin setups " << lin_setups
    << ", err test fails " << err_test_fails << ", newton iters " << nonlin_iters << ", newton conv fails "
    << nonlin_conv_fails << ", jac evals " << jac_evals << ", lin iters " << lin_iters << ", lin conv fails "
    << lin_conv_fails << ", prec setups " << prec_evals << ", prec solves " << prec_solves
    << ", quad rhs evals " << quad_rhs_evals << ", last order " << last_order << ", last step " << last_step
    << " s, reinits " << reinits << ", rebuilds " << rebuilds << ", pattern rebuilds " << pattern_rebuilds;
  if (steps > 0)
    o << ", newton iters/step " << static_cast<double>(nonlin_iters) / static_cast<double>(steps);
  if (nonlin_iters > 0)
    o << ", lin iters/newton " << static_cast<double>(lin_iters) / static_cast<double>(nonlin_iters);
  return o.str();
}

ThermalIntegrator::ThermalIntegrator(ThermalNetwork& network, double t0, IntegratorOptions options)
    : net_(network), opt_(options), t_(t0), t0_(t0) {
  if (!(opt_.rtol > 0.0) || !(opt_.atol_K > 0.0))
    throw ConfigError("", 0, 0, "thermal.rtol/atol", "", "tolerances must be > 0");
  net_.compile();
  E0_ = net_.stored_energy();
  net_.start_ledger();
  build();
}

ThermalIntegrator::~ThermalIntegrator() = default;

void ThermalIntegrator::build() {
  // Keep what the previous CVODE instance had integrated.
  if (impl_) {
    harvest_quadratures();
    base_stats_ = stats();
    ++base_stats_.rebuilds;
  }
  impl_.reset();
  net_.compile();
  auto impl = std::make_unique<Impl>();
  impl->self = this;
  SUNContext ctx = nullptr;
  check(compat::context_create(&ctx), "SUNContext_Create");
  impl->ctx.reset(ctx);
  const auto n = static_cast<sunindextype>(net_.state_size());
  if (n == 0) throw SimulationError("thermal network has no state nodes");

  // Setup the state vector (node enthalpies) and per-node absolute tolerances.
  impl->y.reset(check_ptr(N_VNew_Serial(n, ctx), "N_VNew_Serial"));
  impl->abstol.reset(check_ptr(N_VNew_Serial(n, ctx), "N_VNew_Serial"));
  net_.pack_state(N_VGetArrayPointer(impl->y.get()));
  net_.state_tolerances(opt_.atol_K, N_VGetArrayPointer(impl->abstol.get()));

  // Setup CVODES.
  impl->cv.reset(check_ptr(CVodeCreate(CV_BDF, ctx), "CVodeCreate"));
  void* cv = impl->cv.get();
  check(CVodeInit(cv, Impl::rhs, t_, impl->y.get()), "CVodeInit");
  check(CVodeSVtolerances(cv, opt_.rtol, impl->abstol.get()), "CVodeSVtolerances");
  check(CVodeSetUserData(cv, impl.get()), "CVodeSetUserData");
  check(CVodeSetMaxNumSteps(cv, opt_.max_steps), "CVodeSetMaxNumSteps");
  check(CVodeSetMaxOrd(cv, opt_.max_order), "CVodeSetMaxOrd");
  check(CVodeSetMaxErrTestFails(cv, opt_.max_err_test_fails), "CVodeSetMaxErrTestFails");
  check(CVodeSetMaxConvFails(cv, opt_.max_conv_fails), "CVodeSetMaxConvFails");
  if (opt_.max_step > 0.0) check(CVodeSetMaxStep(cv, opt_.max_step), "CVodeSetMaxStep");

  // Quadratures: boundary, coolant and diagnostic heat flows.
  impl->nq = net_.num_quadratures();
  for (const auto& term : net_.quadrature_terms()) impl->term_names.push_back(term.name);
  if (impl->nq > 0) {
    impl->yQ.reset(check_ptr(N_VNew_Serial(static_cast<sunindextype>(impl->nq), ctx), "N_VNew_Serial"));
    N_VConst(0.0, impl->yQ.get());
    check(CVodeQuadInit(cv, Impl::quad, impl->yQ.get()), "CVodeQuadInit");
    check(CVodeQuadSStolerances(cv, opt_.quad_rtol, opt_.quad_atol_J), "CVodeQuadSStolerances");
    check(CVodeSetQuadErrCon(cv, opt_.quad_error_control ? SUNTRUE : SUNFALSE), "CVodeSetQuadErrCon");
  }

  // Create the linear solver.
  const bool klu = opt_.solver == LinearSolverKind::Klu;
  net_.jacobian_pattern(klu, impl->rows, impl->cols);
  impl->pattern.build(n, impl->rows, impl->cols);
  impl->A.reset(check_ptr(SUNSparseMatrix(n, n, std::max<sunindextype>(impl->pattern.nnz(), 1), CSC_MAT, ctx),
                          "SUNSparseMatrix"));
  impl->pattern.write_pattern(impl->A.get());
  if (klu) {
    impl->ls.reset(check_ptr(SUNLinSol_KLU(impl->y.get(), impl->A.get(), ctx), "SUNLinSol_KLU"));
    check(SUNLinSol_KLUSetOrdering(impl->ls.get(), opt_.klu_ordering), "SUNLinSol_KLUSetOrdering");
    check(CVodeSetLinearSolver(cv, impl->ls.get(), impl->A.get()), "CVodeSetLinearSolver");
    check(CVodeSetJacFn(cv, Impl::jac), "CVodeSetJacFn");
    // Re-evaluate the Jacobian at every linear-solver setup: after a contact-pattern change a saved
    // Jacobian of the old pattern must never be reused.
    check(CVodeSetJacEvalFrequency(cv, 1), "CVodeSetJacEvalFrequency");
  } else {
    impl->ls.reset(
        check_ptr(SUNLinSol_SPGMR(impl->y.get(), SUN_PREC_LEFT, opt_.krylov_dim, ctx), "SUNLinSol_SPGMR"));
    check(CVodeSetLinearSolver(cv, impl->ls.get(), nullptr), "CVodeSetLinearSolver");
    impl->pre_ls.reset(check_ptr(SUNLinSol_KLU(impl->y.get(), impl->A.get(), ctx), "SUNLinSol_KLU"));
    check(SUNLinSol_KLUSetOrdering(impl->pre_ls.get(), opt_.klu_ordering), "SUNLinSol_KLUSetOrdering");
    check(SUNLinSolInitialize(impl->pre_ls.get()), "SUNLinSolInitialize");
    check(CVodeSetPreconditioner(cv, Impl::psetup, Impl::psolve), "CVodeSetPreconditioner");
    check(CVodeSetEpsLin(cv, opt_.eps_lin), "CVodeSetEpsLin");
  }
  impl_ = std::move(impl);
  structure_seen_ = net_.structure_version();
  state_seen_ = net_.state_version();
  contact_seen_ = net_.contact_version();
  source_energy_.resize(net_.source_account_names().size(), 0.0);
}

void ThermalIntegrator::harvest_quadratures() {
  if (!impl_ || impl_->nq == 0 || !impl_->advanced) return;
  sunrealtype tq = 0.0;
  check(CVodeGetQuad(impl_->cv.get(), &tq, impl_->yQ.get()), "CVodeGetQuad");
  const double* q = N_VGetArrayPointer(impl_->yQ.get());
  for (std::size_t i = 0; i < impl_->nq; ++i) quad_done_[impl_->term_names[i]] += q[i];
  N_VConst(0.0, impl_->yQ.get());
}

void ThermalIntegrator::sync() {
  if (net_.structure_version() != structure_seen_) {
    // New or removed nodes/edges/accounts: the number of states or quadratures may change.
    build();
    return;
  }
  if (net_.state_version() != state_seen_) {
    // Temperatures were overwritten: restart BDF from the new state.
    harvest_quadratures();
    base_stats_ = stats();  // CVodeReInit zeroes CVODE's counters
    net_.pack_state(N_VGetArrayPointer(impl_->y.get()));
    check(CVodeReInit(impl_->cv.get(), t_, impl_->y.get()), "CVodeReInit");
    if (impl_->nq > 0) check(CVodeQuadReInit(impl_->cv.get(), impl_->yQ.get()), "CVodeQuadReInit");
    impl_->advanced = false;
    state_seen_ = net_.state_version();
    ++base_stats_.reinits;
  }
  if (net_.contact_version() != contact_seen_) {
    net_.compile();  // validates contacts against removed nodes
    if (opt_.solver == LinearSolverKind::Klu) {
      // Same slots as before (the coupling re-added the same contacts): values only, nothing to do.
      std::vector<std::int64_t> rows, cols;
      net_.jacobian_pattern(true, rows, cols);
      if (rows != impl_->rows || cols != impl_->cols) {
        impl_->rows = std::move(rows);
        impl_->cols = std::move(cols);
        impl_->pattern.build(static_cast<std::int64_t>(net_.state_size()), impl_->rows, impl_->cols);
        // REINIT_FULL frees KLU's factorization; if CVODE then solves before its next setup, KLU
        // reports a recoverable failure and CVODE calls setup (counted as a linear-solver failure),
        // which re-evaluates the Jacobian (CVodeSetJacEvalFrequency(1)) on the new pattern.
        check(SUNLinSol_KLUReInit(impl_->ls.get(), impl_->A.get(),
                                  std::max<std::int64_t>(impl_->pattern.nnz(), 1), SUNKLU_REINIT_FULL),
              "SUNLinSol_KLUReInit");
        impl_->pattern.write_pattern(impl_->A.get());
        ++base_stats_.pattern_rebuilds;
      }
    }
    contact_seen_ = net_.contact_version();
  }
}

void ThermalIntegrator::advance(double t_target) {
  sync();
  if (!(t_target > t_)) return;
  void* cv = impl_->cv.get();
  if (opt_.reinit_each_window && t_ > t0_) {
    harvest_quadratures();
    base_stats_ = stats();  // CVodeReInit zeroes CVODE's counters
    check(CVodeReInit(cv, t_, impl_->y.get()), "CVodeReInit");
    if (impl_->nq > 0) check(CVodeQuadReInit(cv, impl_->yQ.get()), "CVodeQuadReInit");
    impl_->advanced = false;
    ++base_stats_.reinits;
  }
  check(CVodeSetStopTime(cv, t_target), "CVodeSetStopTime");
  const double t_start = t_;
  sunrealtype tret = t_;
  while (tret < t_target) {
    const int flag = CVode(cv, t_target, impl_->y.get(), &tret, CV_NORMAL);
    if (flag < 0) {
      Diagnosis d;
      d.time_s = tret;
      d.cause = std::string("SUNDIALS CVode returned flag ") + std::to_string(flag) + " (" + flag_name(flag) +
                ") while advancing the thermal network to t = " + std::to_string(t_target) + " s";
      d.hint =
          "a negative or non-finite conductance or source, or tolerances too tight; see the CVODE statistics";
      throw SimulationError(d);
    }
    impl_->advanced = true;
  }
  t_ = tret;
  net_.unpack_state(N_VGetArrayPointer(impl_->y.get()));
  source_energy_.resize(net_.source_account_names().size(), 0.0);
  for (std::size_t a = 0; a < source_energy_.size(); ++a)
    source_energy_[a] += net_.source_account_power(static_cast<int>(a)) * (t_ - t_start);
}

IntegratorStats ThermalIntegrator::stats() const {
  IntegratorStats s = base_stats_;
  if (!impl_) return s;
  void* cv = impl_->cv.get();
  long v = 0;
  auto add = [&](int (*fn)(void*, long*), long& field, const char* name) {
    v = 0;
    check(fn(cv, &v), name);
    field += v;
  };
  add(CVodeGetNumSteps, s.steps, "CVodeGetNumSteps");
  add(CVodeGetNumRhsEvals, s.rhs_evals, "CVodeGetNumRhsEvals");
  add(CVodeGetNumLinSolvSetups, s.lin_setups, "CVodeGetNumLinSolvSetups");
  add(CVodeGetNumErrTestFails, s.err_test_fails, "CVodeGetNumErrTestFails");
  add(CVodeGetNumNonlinSolvIters, s.nonlin_iters, "CVodeGetNumNonlinSolvIters");
  add(CVodeGetNumNonlinSolvConvFails, s.nonlin_conv_fails, "CVodeGetNumNonlinSolvConvFails");
  add(CVodeGetNumJacEvals, s.jac_evals, "CVodeGetNumJacEvals");
  add(CVodeGetNumLinIters, s.lin_iters, "CVodeGetNumLinIters");
  add(CVodeGetNumLinConvFails, s.lin_conv_fails, "CVodeGetNumLinConvFails");
  add(CVodeGetNumPrecEvals, s.prec_evals, "CVodeGetNumPrecEvals");
  add(CVodeGetNumPrecSolves, s.prec_solves, "CVodeGetNumPrecSolves");
  if (impl_->nq > 0) add(CVodeGetQuadNumRhsEvals, s.quad_rhs_evals, "CVodeGetQuadNumRhsEvals");
  int order = 0;
  check(CVodeGetLastOrder(cv, &order), "CVodeGetLastOrder");
  s.last_order = order;
  sunrealtype h = 0.0;
  check(CVodeGetLastStep(cv, &h), "CVodeGetLastStep");
  s.last_step = h;
  return s;
}

EnergyAccount ThermalIntegrator::energy_account() {
  EnergyAccount acc;
  acc.t0 = t0_;
  acc.t = t_;
  acc.stored_initial = E0_;
  acc.stored_now = net_.stored_energy();
  // Sources (piecewise constant per window: exact).
  const auto& names = net_.source_account_names();
  for (std::size_t a = 0; a < names.size(); ++a)
    acc.terms.push_back({names[a], a < source_energy_.size() ? source_energy_[a] : 0.0,
                         net_.source_account_power(static_cast<int>(a)), true});
  // Quadratures.
  auto terms = net_.quadrature_terms();
  std::vector<double> rate(terms.size(), 0.0);
  for (auto& term : terms)
    if (auto it = quad_done_.find(term.name); it != quad_done_.end()) term.joules = it->second;
  if (impl_ && impl_->nq > 0) {
    if (impl_->advanced) {
      sunrealtype tq = 0.0;
      check(CVodeGetQuad(impl_->cv.get(), &tq, impl_->yQ.get()), "CVodeGetQuad");
      // by name: the network's terms may have changed since this instance was built
      const double* cur = N_VGetArrayPointer(impl_->yQ.get());
      for (std::size_t i = 0; i < impl_->nq; ++i)
        for (auto& term : terms)
          if (term.name == impl_->term_names[i]) term.joules += cur[i];
    }
    std::vector<double> H(net_.state_size());
    net_.pack_state(H.data());
    net_.quadrature_rates(H.data(), rate.data());
  }
  for (std::size_t i = 0; i < terms.size(); ++i) {
    terms[i].watts = rate[i];
    acc.terms.push_back(terms[i]);
  }
  acc.terms.push_back({"carried_in", net_.carried_in(), 0.0, true});
  acc.terms.push_back({"carried_out", -net_.carried_out(), 0.0, true});
  acc.terms.push_back({"temperature_resets", net_.temperature_resets(), 0.0, true});
  double sum = 0.0, abs_sum = 0.0;
  for (const auto& t : acc.terms)
    if (t.in_balance) sum += t.joules, abs_sum += std::abs(t.joules);
  acc.residual = (acc.stored_now - acc.stored_initial) - sum;
  const double scale = std::max({std::abs(acc.stored_now - acc.stored_initial), abs_sum, 1e-300});
  acc.residual_rel = acc.residual / scale;
  acc.residual_vs_stored = acc.residual / std::max(std::abs(acc.stored_now), 1e-300);
  return acc;
}

void ThermalIntegrator::save_checkpoint(ckpt::Writer& w) {
  std::map<std::string, double> done = quad_done_;  // what harvest_quadratures would make of it
  if (impl_ && impl_->nq > 0 && impl_->advanced) {
    sunrealtype tq = 0.0;
    check(CVodeGetQuad(impl_->cv.get(), &tq, impl_->yQ.get()), "CVodeGetQuad");
    const double* q = N_VGetArrayPointer(impl_->yQ.get());
    for (std::size_t i = 0; i < impl_->nq; ++i) done[impl_->term_names[i]] += q[i];
  }
  w.tag("TINT");
  w.pod(t_), w.pod(t0_), w.pod(E0_);
  w.count(done.size());
  for (const auto& [name, J] : done) w.str(name), w.pod(J);
  w.vec(source_energy_);
  const IntegratorStats s = stats();
  w.pod(s.steps), w.pod(s.rhs_evals), w.pod(s.lin_setups), w.pod(s.err_test_fails), w.pod(s.nonlin_iters);
  w.pod(s.nonlin_conv_fails), w.pod(s.jac_evals), w.pod(s.lin_iters), w.pod(s.lin_conv_fails);
  w.pod(s.prec_evals), w.pod(s.prec_solves), w.pod(s.quad_rhs_evals), w.pod(s.reinits), w.pod(s.rebuilds);
  w.pod(s.pattern_rebuilds);
}

void ThermalIntegrator::restore_checkpoint(ckpt::Reader& r) {
  r.tag("TINT");
  const double t = r.pod<double>("integrator time"), t0 = r.pod<double>("integrator time");
  const double E0 = r.pod<double>("integrator E0");
  const uint64_t n = r.count("integrator terms");
  if (n > 4096) r.fail("corrupted data: count of integrator terms");
  std::map<std::string, double> done;
  for (uint64_t k = 0; k < n; ++k) {
    std::string name = r.str("integrator term");
    done[name] = r.pod<double>("integrator term");
  }
  std::vector<double> sources;
  r.vec(sources, "integrator sources");
  IntegratorStats s;
  s.steps = r.pod<long>("stats"), s.rhs_evals = r.pod<long>("stats"), s.lin_setups = r.pod<long>("stats");
  s.err_test_fails = r.pod<long>("stats"), s.nonlin_iters = r.pod<long>("stats");
  s.nonlin_conv_fails = r.pod<long>("stats"), s.jac_evals = r.pod<long>("stats");
  s.lin_iters = r.pod<long>("stats"), s.lin_conv_fails = r.pod<long>("stats");
  s.prec_evals = r.pod<long>("stats"), s.prec_solves = r.pod<long>("stats");
  s.quad_rhs_evals = r.pod<long>("stats"), s.reinits = r.pod<long>("stats"),
  s.rebuilds = r.pod<long>("stats");
  s.pattern_rebuilds = r.pod<long>("stats");
  if (!(t >= t0)) r.fail("corrupted data: the integrator's time is before its start");
  t_ = t, t0_ = t0, E0_ = E0;
  quad_done_ = std::move(done);
  source_energy_ = std::move(sources);
  base_stats_ = s;
  impl_.reset();        // the next advance builds a fresh instance from the network's (restored) state
  structure_seen_ = 0;  // versions start at 1: forces that build
}

}  // namespace gt::thermal
