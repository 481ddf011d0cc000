// A small TOWR/ifopt-like NLP: named variable sets, constraint sets and cost
// terms. Every constraint set fills only its own rows and its own Jacobian
// block, in a sparsity pattern fixed once at finalize(). The Ipopt adapter
// (ipopt_adapter.hpp) only talks to Problem.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace cosmos::opt {

constexpr double kInf = 1e20;  // Ipopt's default "no bound"

// A contiguous block of decision variables.
struct VarSet {
  std::string name;
  int offset = 0;           // first index in the full vector x
  int n = 0;
  Eigen::VectorXd lb, ub;   // bounds (+-kInf = none)
  Eigen::VectorXd x0;       // initial guess
  Eigen::VectorXd scale;    // typical magnitude; Ipopt sees x / scale (paper 5.1)
};

// One (row, col) entry of a Jacobian block: row local to the set, col global.
using Nz = std::pair<int, int>;

class ConstraintSet {
 public:
  ConstraintSet(std::string name, int rows) : name_(std::move(name)), rows_(rows) {}
  virtual ~ConstraintSet() = default;
  const std::string& name() const { return name_; }
  int rows() const { return rows_; }
  // Row bounds (rows_ each). Default: equality g = 0.
  virtual void bounds(double* lb, double* ub) const;
  // g(x) into g[0..rows_).
  virtual void eval(const double* x, double* g) const = 0;
  // The fixed nonzero pattern, appended to nz (called once).
  virtual void structure(std::vector<Nz>* nz) const = 0;
  // Jacobian values in the order structure() gave them.
  virtual void jacobian(const double* x, double* vals) const = 0;
  // Typical magnitude of each row's residual (Ipopt sees g / scale). Default 1.
  virtual void row_scale(double* s) const;
  // Second derivatives, for Ipopt's exact Hessian. hessian_structure appends the fixed
  // pattern of d^2 (lambda . g) / dx^2 as global (row, col) pairs (either triangle; each
  // pair once per set) and returns true; the default returns false: "not provided", and
  // then the whole problem has no exact Hessian.
  virtual bool hessian_structure(std::vector<Nz>* nz) const;
  // The values in structure order, for multipliers lambda[0..rows_).
  virtual void hessian(const double* x, const double* lambda, double* vals) const;

 protected:
  std::string name_;
  int rows_;
};

class CostTerm {
 public:
  explicit CostTerm(std::string name) : name_(std::move(name)) {}
  virtual ~CostTerm() = default;
  const std::string& name() const { return name_; }
  virtual double value(const double* x) const = 0;
  // Adds d value / dx into grad (full length).
  virtual void add_gradient(const double* x, double* grad) const = 0;
  // As ConstraintSet: pattern of d^2 value / dx^2 (global pairs); false = not provided.
  virtual bool hessian_structure(std::vector<Nz>* nz) const;
  // factor * d^2 value / dx^2 in structure order.
  virtual void hessian(const double* x, double factor, double* vals) const;

 private:
  std::string name_;
};

// Constant sparse linear constraints lb <= A x <= ub, built row by row.
class LinearSet : public ConstraintSet {
 public:
  explicit LinearSet(std::string name) : ConstraintSet(std::move(name), 0) {}
  // Adds one row sum_j coef_j x[col_j] in [lb, ub]; returns its local index.
  int add_row(const std::vector<std::pair<int, double>>& terms, double lb, double ub,
              double scale = 1.0);
  void bounds(double* lb, double* ub) const override;
  void eval(const double* x, double* g) const override;
  void structure(std::vector<Nz>* nz) const override;
  void jacobian(const double* x, double* vals) const override;
  void row_scale(double* s) const override;
  bool hessian_structure(std::vector<Nz>*) const override { return true; }  // linear: none

 private:
  std::vector<std::vector<std::pair<int, double>>> rows_terms_;
  std::vector<double> lb_, ub_, scale_;
};

class Problem {
 public:
  // Adds a variable set; returns its offset. All vectors have length n.
  int add_variables(const std::string& name, const Eigen::VectorXd& lb,
                    const Eigen::VectorXd& ub, const Eigen::VectorXd& x0,
                    const Eigen::VectorXd& scale);
  const VarSet& var(const std::string& name) const;
  bool has_var(const std::string& name) const;
  void add_constraint(std::unique_ptr<ConstraintSet> c);
  void add_cost(std::unique_ptr<CostTerm> c);
  // Fixes row offsets and the Jacobian pattern. Call after adding everything.
  void finalize();

  int n() const { return n_; }
  int m() const { return m_; }
  int nnz() const { return static_cast<int>(jac_rows_.size()); }
  const std::vector<VarSet>& var_sets() const { return vars_; }
  const std::vector<std::unique_ptr<ConstraintSet>>& constraint_sets() const { return cons_; }
  int row_offset(size_t set) const { return row_off_[set]; }
  const std::vector<std::unique_ptr<CostTerm>>& cost_terms() const { return costs_; }

  void var_bounds(double* lb, double* ub) const;
  void initial_guess(double* x) const;
  void set_initial_guess(const Eigen::VectorXd& x);
  void var_scale(double* s) const;
  void con_bounds(double* lb, double* ub) const;
  void con_scale(double* s) const;
  double cost(const double* x) const;
  void cost_gradient(const double* x, double* grad) const;
  void constraints(const double* x, double* g) const;
  void jac_pattern(int* rows, int* cols) const;
  void jac_values(const double* x, double* vals) const;

  // Exact Hessian of the Lagrangian  obj_factor f + lambda . g  (lower triangle, the
  // union of every set's pattern, duplicates merged). has_hessian() is false if any set
  // or cost term does not provide one; then hess_nnz() is 0.
  bool has_hessian() const { return has_hess_; }
  // Name of the first set or cost term without second derivatives ("" if none).
  const std::string& hessian_missing() const { return hess_missing_; }
  int hess_nnz() const { return static_cast<int>(hess_rows_.size()); }
  void hess_pattern(int* rows, int* cols) const;  // rows[i] >= cols[i]
  void hess_values(const double* x, double obj_factor, const double* lambda,
                   double* vals) const;

  // Threads for the Jacobian and Hessian evaluations (default 1). The sets are shared
  // out dynamically, but each writes its own buffer and the sums are formed in a fixed
  // order afterwards, so the values are bit-identical for any thread count.
  void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }
  int threads() const { return threads_; }

  // Largest unscaled bound violation of g(x) and of x; sets *worst to the name
  // of the constraint set (or "bounds:<var set>") that has it.
  double max_violation(const double* x, std::string* worst) const;

 private:
  std::vector<VarSet> vars_;
  std::vector<std::unique_ptr<ConstraintSet>> cons_;
  std::vector<std::unique_ptr<CostTerm>> costs_;
  std::vector<int> row_off_, nz_off_;
  std::vector<int> jac_rows_, jac_cols_;
  // Hessian: merged pattern; per set (constraints, then costs) where its entries go.
  void finalize_hessian();
  bool has_hess_ = false;
  std::string hess_missing_;
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<std::vector<int>> hess_slot_;  // set -> slot of each of its entries
  mutable std::vector<std::vector<double>> hess_part_;  // set -> its values (parallel runs)
  mutable std::vector<double> hess_scratch_;
  mutable std::vector<double> hess_cost_;  // set -> CPU s of its last Hessian (scheduling)
  int threads_ = 1;
  int n_ = 0, m_ = 0;
  bool final_ = false;
};

}  // namespace cosmos::opt
