// A cost term divided by the motion's duration T = sum_s t_s: the time average of an
// integral cost (README "The step time": eq. 27 is an integral over a free duration, so
// its value falls with every shorter step by itself). Internal to offline_opt/formulation.
//   f = A / T,  grad f = grad A / T - A / T^2 e,  e = d T / dx (1 at every t_s),
//   hess f = hess A / T - (grad A e^T + e grad A^T) / T^2 + 2 A / T^3 e e^T.
#pragma once

#include <algorithm>
#include <memory>
#include <set>
#include <vector>

#include "gait_problem.hpp"

namespace cosmos::opt::terms {

class PerTimeCost : public CostTerm {
 public:
  PerTimeCost(std::unique_ptr<CostTerm> inner, const GaitProblem* gp)
      : CostTerm(inner->name()), a_(std::move(inner)), gp_(gp) {
    for (int s = 0; s < gp->steps(); ++s) ts_.push_back(gp->step(s).ts);
  }
  double value(const double* x) const override { return a_->value(x) / T(x); }
  void add_gradient(const double* x, double* grad) const override {
    const double T0 = T(x), A = a_->value(x);
    std::vector<double> g(gp_->nlp().n(), 0.0);
    a_->add_gradient(x, g.data());
    for (size_t i = 0; i < g.size(); ++i) grad[i] += g[i] / T0;
    for (int c : ts_) grad[c] -= A / (T0 * T0);
  }
  bool hessian_structure(std::vector<Nz>* nz) const override {
    std::vector<Nz> inner;
    if (!a_->hessian_structure(&inner)) return false;
    inner_nnz_ = inner.size();
    std::set<int> cols;
    for (const auto& [r, c] : inner) cols.insert(r), cols.insert(c);
    for (int c : ts_) cols.insert(c);
    support_.assign(cols.begin(), cols.end());
    *nz = inner;
    for (int i : support_)
      for (int c : ts_) nz->push_back({std::max(i, c), std::min(i, c)});
    return true;
  }
  void hessian(const double* x, double factor, double* v) const override {
    const double T0 = T(x), A = a_->value(x);
    a_->hessian(x, factor / T0, v);
    std::vector<double> g(gp_->nlp().n(), 0.0);
    a_->add_gradient(x, g.data());
    v += inner_nnz_;
    // (i, t_s) for i in the support: -(g_i e_c + e_i g_c) / T^2 + 2 A / T^3 e_i e_c, with
    // the pair (c, c) appearing once per c: its value is -2 g_c / T^2 + 2 A / T^3 there and
    // (c', c) for c' != c another t_s gets -(g_c' + g_c) / T^2 + 2 A / T^3 ... once per
    // ordered (c', c): halve the symmetric part so the pair's two listings sum to it.
    for (int i : support_)
      for (int c : ts_) {
        const bool i_ts = std::find(ts_.begin(), ts_.end(), i) != ts_.end();
        double h;
        if (!i_ts) h = -g[i] / (T0 * T0);
        else if (i == c) h = -2 * g[c] / (T0 * T0) + 2 * A / (T0 * T0 * T0);
        else h = 0.5 * (-(g[i] + g[c]) / (T0 * T0) + 2 * A / (T0 * T0 * T0));
        *v++ = factor * h;
      }
  }

 private:
  double T(const double* x) const {
    double t = 0;
    for (int c : ts_) t += x[c];
    return t;
  }
  std::unique_ptr<CostTerm> a_;
  const GaitProblem* gp_;
  std::vector<int> ts_;
  mutable size_t inner_nnz_ = 0;
  mutable std::vector<int> support_;
};

}  // namespace cosmos::opt::terms
