// The cost over all nodes, sum_s (t_s/2) sum_k w_k phi(x_sk), the quadrature of eq. (27),
// and the generic second derivatives of one node's scalar phi. A node's inputs x_sk are
// (q, qd) (NI = 32) or (q, qd, u) (NI = 42). Internal to offline_opt/formulation (costs/*.cpp).
#pragma once

#include <cosmos/dyn/autodiff.hpp>
#include <cosmos/dyn/hessian.hpp>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "gait_problem.hpp"
#include "terms.hpp"

namespace cosmos::opt::terms {

// ---- second derivatives of one node's scalar phi, packed lower over its NI inputs ----
// Generic: one Dual2<NI> pass.
template <class F, int NI = 2 * kN>
struct DenseNodeHessian {
  F f;
  void operator()(const double* in, double* he) const {
    const double one = 1.0;
    double e;
    dyn::value_and_weighted_hessian<NI, 1>(f, in, &one, &e, he);
  }
};

// ---- costs over all nodes: sum_s (ts_s/2) sum_k w_k phi(x_sk)  ----
// phi = weight (e_sk - E)^2 for the energy objective, with E the variable "energy_ref"
// that the set energy_reference holds equal to e at the first node (the objective's
// reference, eq. 20); phi = weight (e_sk - target)^2 for the speed MSE and the energy
// rate (no reference).
// E as a variable keeps every node's Hessian block coupled to one scalar instead of to
// the first node's 32 states (docs/benchmarks.md "offline_opt: speed").
template <class F, class H = DenseNodeHessian<F>, int NI = 2 * kN>
class NodeQuadratureCost : public CostTerm {
  static_assert(NI == 2 * kN || NI == 2 * kN + kU, "a node's inputs are (q, qd) or (q, qd, u)");

 public:
  // ref_col: column of E, or -1 for the fixed target.
  NodeQuadratureCost(std::string name, F f, H h, const GaitProblem* gp, double weight,
                     int ref_col, double target)
      : CostTerm(std::move(name)), f_(f), h_(std::move(h)), gp_(gp), w_(weight), ref_(ref_col),
        target_(target) {}

  double value(const double* x) const override {
    const double ref = reference(x);
    double sum = 0, e;
    for (int s = 0; s < gp_->steps(); ++s)
      for (int k = 0; k < gp_->nodes(); ++k) {
        node(x, s, k, &e, nullptr);
        sum += 0.5 * x[gp_->step(s).ts] * gp_->transcription().w(k) * (e - ref) * (e - ref);
      }
    return w_ * sum;
  }
  void add_gradient(const double* x, double* grad) const override {
    const double ref = reference(x);
    double e, J[NI];
    for (int s = 0; s < gp_->steps(); ++s) {
      const StepIndex& si = gp_->step(s);
      for (int k = 0; k < gp_->nodes(); ++k) {
        node(x, s, k, &e, J);
        const double c = 0.5 * x[si.ts] * gp_->transcription().w(k), d = e - ref;
        grad[si.ts] += w_ * 0.5 * gp_->transcription().w(k) * d * d;
        const auto a = node_cols(s, k);
        for (int i = 0; i < NI; ++i) grad[a[i]] += w_ * 2 * c * d * J[i];
        if (ref_ >= 0) grad[ref_] -= w_ * 2 * c * d;
      }
    }
  }
  // Per node (x = its q, qd; c = w ts w_k / 2, d = e - E): d2/dx2 c d^2 = 2c (g gᵀ + d He),
  // d2/dx dE = -2c g, d2/dE2 = 2c; with ts: w w_k d g and -w w_k d.
  bool hessian_structure(std::vector<Nz>* nz) const override {
    for (int s = 0; s < gp_->steps(); ++s)
      for (int k = 0; k < gp_->nodes(); ++k) {
        const auto a = node_cols(s, k);
        const int ts = gp_->step(s).ts;
        for (int i = 0; i < NI; ++i) {
          for (int j = 0; j <= i; ++j) nz->push_back({a[i], a[j]});
          nz->push_back({a[i], ts});
          if (ref_ >= 0) nz->push_back({a[i], ref_});
        }
        if (ref_ >= 0) nz->push_back({ts, ref_});
      }
    if (ref_ >= 0) nz->push_back({ref_, ref_});
    return true;
  }
  void hessian(const double* x, double factor, double* v) const override {
    constexpr int kH = NI * (NI + 1) / 2;
    const double ref = reference(x);
    double in[NI], e, he[kH], ge[NI], ee = 0;
    for (int s = 0; s < gp_->steps(); ++s)
      for (int k = 0; k < gp_->nodes(); ++k) {
        node_in(x, s, k, in);
        h_(in, he);
        dyn::value_and_jacobian<NI, 1>(f_, in, &e, ge);
        const double wk = gp_->transcription().w(k), c = factor * w_ * 0.5 * x[gp_->step(s).ts] * wk;
        const double d = e - ref, cts = factor * w_ * wk * d;
        for (int i = 0, t = 0; i < NI; ++i) {
          for (int j = 0; j <= i; ++j, ++t) *v++ = 2 * c * (ge[i] * ge[j] + d * he[t]);
          *v++ = cts * ge[i];
          if (ref_ >= 0) *v++ = -2 * c * ge[i];
        }
        if (ref_ >= 0) *v++ = -cts;
        ee += 2 * c;
      }
    if (ref_ >= 0) *v++ = ee;
  }

 private:
  double reference(const double* x) const { return ref_ >= 0 ? x[ref_] : target_; }
  std::array<int, NI> node_cols(int s, int k) const {
    const StepIndex& si = gp_->step(s);
    std::array<int, NI> a;
    for (int i = 0; i < kN; ++i) a[i] = si.q + kN * k + i, a[kN + i] = si.qd + kN * k + i;
    for (int j = 2 * kN; j < NI; ++j) a[j] = si.u + kU * k + (j - 2 * kN);
    return a;
  }
  void node_in(const double* x, int s, int k, double* in) const {
    const auto a = node_cols(s, k);
    for (int i = 0; i < NI; ++i) in[i] = x[a[i]];
  }
  void node(const double* x, int s, int k, double* e, double* J) const {
    double in[NI];
    node_in(x, s, k, in);
    if (J)
      dyn::value_and_jacobian<NI, 1>(f_, in, e, J);
    else
      f_(static_cast<const double*>(in), e);
  }
  F f_;
  H h_;
  const GaitProblem* gp_;
  double w_;
  int ref_;
  double target_;
};

}  // namespace cosmos::opt::terms
