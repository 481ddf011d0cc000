#include "nlp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cosmos::opt {

void ConstraintSet::bounds(double* lb, double* ub) const {
  std::fill(lb, lb + rows_, 0.0);
  std::fill(ub, ub + rows_, 0.0);
}

void ConstraintSet::row_scale(double* s) const { std::fill(s, s + rows_, 1.0); }

int LinearSet::add_row(const std::vector<std::pair<int, double>>& terms, double lb,
                       double ub, double scale) {
  rows_terms_.push_back(terms);
  lb_.push_back(lb);
  ub_.push_back(ub);
  scale_.push_back(scale);
  return rows_++;
}

void LinearSet::bounds(double* lb, double* ub) const {
  std::copy(lb_.begin(), lb_.end(), lb);
  std::copy(ub_.begin(), ub_.end(), ub);
}

void LinearSet::eval(const double* x, double* g) const {
  for (int r = 0; r < rows_; ++r) {
    double s = 0;
    for (const auto& [c, a] : rows_terms_[r]) s += a * x[c];
    g[r] = s;
  }
}

void LinearSet::structure(std::vector<Nz>* nz) const {
  for (int r = 0; r < rows_; ++r)
    for (const auto& t : rows_terms_[r]) nz->push_back({r, t.first});
}

void LinearSet::jacobian(const double*, double* vals) const {
  for (const auto& row : rows_terms_)
    for (const auto& t : row) *vals++ = t.second;
}

void LinearSet::row_scale(double* s) const { std::copy(scale_.begin(), scale_.end(), s); }

int Problem::add_variables(const std::string& name, const Eigen::VectorXd& lb,
                           const Eigen::VectorXd& ub, const Eigen::VectorXd& x0,
                           const Eigen::VectorXd& scale) {
  if (final_) throw std::logic_error("add_variables after finalize");
  if (has_var(name)) throw std::logic_error("duplicate variable set " + name);
  VarSet v{name, n_, static_cast<int>(lb.size()), lb, ub, x0, scale};
  if (ub.size() != v.n || x0.size() != v.n || scale.size() != v.n)
    throw std::logic_error("variable set " + name + ": size mismatch");
  vars_.push_back(v);
  n_ += v.n;
  return v.offset;
}

bool Problem::has_var(const std::string& name) const {
  return std::any_of(vars_.begin(), vars_.end(), [&](const VarSet& v) { return v.name == name; });
}

const VarSet& Problem::var(const std::string& name) const {
  for (const auto& v : vars_)
    if (v.name == name) return v;
  throw std::logic_error("no variable set " + name);
}

void Problem::add_constraint(std::unique_ptr<ConstraintSet> c) { cons_.push_back(std::move(c)); }
void Problem::add_cost(std::unique_ptr<CostTerm> c) { costs_.push_back(std::move(c)); }

void Problem::finalize() {
  m_ = 0;
  row_off_.clear();
  nz_off_.clear();
  jac_rows_.clear();
  jac_cols_.clear();
  for (const auto& c : cons_) {
    row_off_.push_back(m_);
    nz_off_.push_back(static_cast<int>(jac_rows_.size()));
    std::vector<Nz> nz;
    c->structure(&nz);
    for (const auto& [r, col] : nz) {
      if (r < 0 || r >= c->rows() || col < 0 || col >= n_)
        throw std::logic_error("constraint set " + c->name() + ": entry out of range");
      jac_rows_.push_back(m_ + r);
      jac_cols_.push_back(col);
    }
    m_ += c->rows();
  }
  final_ = true;
}

void Problem::var_bounds(double* lb, double* ub) const {
  for (const auto& v : vars_) {
    Eigen::Map<Eigen::VectorXd>(lb + v.offset, v.n) = v.lb;
    Eigen::Map<Eigen::VectorXd>(ub + v.offset, v.n) = v.ub;
  }
}

void Problem::initial_guess(double* x) const {
  for (const auto& v : vars_) Eigen::Map<Eigen::VectorXd>(x + v.offset, v.n) = v.x0;
}

void Problem::set_initial_guess(const Eigen::VectorXd& x) {
  for (auto& v : vars_) v.x0 = x.segment(v.offset, v.n);
}

void Problem::var_scale(double* s) const {
  for (const auto& v : vars_) Eigen::Map<Eigen::VectorXd>(s + v.offset, v.n) = v.scale;
}

void Problem::con_bounds(double* lb, double* ub) const {
  for (size_t i = 0; i < cons_.size(); ++i) cons_[i]->bounds(lb + row_off_[i], ub + row_off_[i]);
}

void Problem::con_scale(double* s) const {
  for (size_t i = 0; i < cons_.size(); ++i) cons_[i]->row_scale(s + row_off_[i]);
}

double Problem::cost(const double* x) const {
  double f = 0;
  for (const auto& c : costs_) f += c->value(x);
  return f;
}

void Problem::cost_gradient(const double* x, double* grad) const {
  std::fill(grad, grad + n_, 0.0);
  for (const auto& c : costs_) c->add_gradient(x, grad);
}

void Problem::constraints(const double* x, double* g) const {
  for (size_t i = 0; i < cons_.size(); ++i) cons_[i]->eval(x, g + row_off_[i]);
}

void Problem::jac_pattern(int* rows, int* cols) const {
  std::copy(jac_rows_.begin(), jac_rows_.end(), rows);
  std::copy(jac_cols_.begin(), jac_cols_.end(), cols);
}

void Problem::jac_values(const double* x, double* vals) const {
  for (size_t i = 0; i < cons_.size(); ++i) cons_[i]->jacobian(x, vals + nz_off_[i]);
}

double Problem::max_violation(const double* x, std::string* worst) const {
  std::vector<double> g(m_), lb(m_), ub(m_);
  constraints(x, g.data());
  con_bounds(lb.data(), ub.data());
  double vmax = 0;
  std::string name = "none";
  for (size_t i = 0; i < cons_.size(); ++i)
    for (int r = 0; r < cons_[i]->rows(); ++r) {
      const int k = row_off_[i] + r;
      const double v = std::max({lb[k] - g[k], g[k] - ub[k], 0.0});
      if (!(v <= vmax)) {  // also catches NaN
        vmax = std::isnan(v) ? INFINITY : v;
        name = cons_[i]->name();
      }
    }
  for (const auto& vs : vars_)
    for (int j = 0; j < vs.n; ++j) {
      const double xv = x[vs.offset + j];
      const double v = std::max({vs.lb(j) - xv, xv - vs.ub(j), 0.0});
      if (v > vmax) {
        vmax = v;
        name = "bounds:" + vs.name;
      }
    }
  if (worst) *worst = name;
  return vmax;
}

}  // namespace cosmos::opt
