// A Problem re-posed over fewer variables: some of its variable sets are not decision
// variables but functions of the others,
//     z_d = (2 / x_t)^p  sum_i a_i x_i        (x_t, x_i kept; p = 1 or 2),
// e.g. LGL's q̇ = (2/t_s) D q and q̈ = (2/t_s)^2 D^2 q. The reduced problem's constraint
// sets and cost terms wrap the full problem's ones unchanged (chain rule on the Jacobian,
// T^T H T plus the substitution's own curvature on the Hessian); constraint sets that the
// substitution satisfies identically (the defects it solves) are left out, and the finite
// bounds of a substituted set become rows "bounds:<set>". The full problem keeps its
// layout, so everything that reads a solution (exports, analysis, stored files) uses
// expand().
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "nlp.hpp"

namespace cosmos::opt {

// One substituted column of the full problem: (2 / z[t])^power sum_i a_i z[col_i], where t
// and every col_i are columns of the full problem that are kept (not substituted).
struct DerivedColumn {
  int t = -1;
  int power = 1;
  std::vector<std::pair<int, double>> terms;  // (full column, a_i)
};

// Full-problem columns <-> reduced columns, and the substituted columns' values and first
// derivatives. Shared (read-only) by the wrapped sets.
struct SubstitutionMap {
  std::vector<int> reduced_of;            // full column -> reduced column, -1 if substituted
  std::vector<int> derived_of;            // full column -> index into derived, -1 if kept
  std::vector<DerivedColumn> derived;     // with reduced column indices
  int n_full = 0, n_reduced = 0;
  // z[d] for a substituted column (reduced x).
  double value(int d, const double* x) const;
  // The reduced columns z[d] depends on (the terms, then t) and dz[d]/dx there, given z[d].
  int support_size(int d) const { return static_cast<int>(derived[d].terms.size()) + 1; }
  int support_col(int d, int k) const;
  void derivatives(int d, const double* x, double zd, double* dz) const;
};

class ReducedProblem {
 public:
  // full: finalized. substituted: (variable set name, one DerivedColumn per entry of the
  // set, full column indices). dropped: names of constraint sets that the substitution
  // satisfies identically; checked at a perturbed point (std::logic_error if not).
  ReducedProblem(const Problem& full,
                 const std::vector<std::pair<std::string, std::vector<DerivedColumn>>>& substituted,
                 const std::vector<std::string>& dropped);
  Problem& problem() { return p_; }
  const Problem& problem() const { return p_; }

  // Reduced x (problem().n()) -> full x (full.n()) and back (the kept entries).
  Eigen::VectorXd expand(const Eigen::VectorXd& x) const;
  Eigen::VectorXd reduce(const Eigen::VectorXd& z) const;
  // Multipliers between the layouts: a substituted column's bound multipliers are its
  // bound row's multiplier (z_u - z_l); the dropped sets' rows have none (0 when expanded).
  void reduce_duals(const Eigen::VectorXd& zl, const Eigen::VectorXd& zu, const Eigen::VectorXd& lam,
                    Eigen::VectorXd* rzl, Eigen::VectorXd* rzu, Eigen::VectorXd* rlam) const;
  void expand_duals(const Eigen::VectorXd& rzl, const Eigen::VectorXd& rzu, const Eigen::VectorXd& rlam,
                    Eigen::VectorXd* zl, Eigen::VectorXd* zu, Eigen::VectorXd* lam) const;

 private:
  const Problem& full_;
  std::shared_ptr<SubstitutionMap> map_;
  std::vector<int> full_row_of_;     // reduced row -> full row, -1 for a bound row
  std::vector<int> bound_col_of_;    // reduced row -> substituted full column (bound rows)
  std::vector<std::unique_ptr<ConstraintSet>> bounds_;  // the bound rows' sets before wrapping
  Problem p_;                        // last: its sets point into the members above
};

}  // namespace cosmos::opt
