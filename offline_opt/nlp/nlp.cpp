#include "nlp.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <ctime>
#include <functional>
#include <stdexcept>
#include <thread>

namespace cosmos::opt {

namespace {
double thread_cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
// fn(0) .. fn(n - 1) on up to `threads` threads (this one included), items handed out
// one at a time in index order.
void parallel_for(int threads, size_t n, const std::function<void(size_t)>& fn) {
  if (threads <= 1 || n <= 1) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < n;) fn(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads && size_t(t) < n; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}
}  // namespace

void ConstraintSet::bounds(double* lb, double* ub) const {
  std::fill(lb, lb + rows_, 0.0);
  std::fill(ub, ub + rows_, 0.0);
}

void ConstraintSet::row_scale(double* s) const { std::fill(s, s + rows_, 1.0); }
bool ConstraintSet::hessian_structure(std::vector<Nz>*) const { return false; }
void ConstraintSet::hessian(const double*, const double*, double*) const {}
bool CostTerm::hessian_structure(std::vector<Nz>*) const { return false; }
void CostTerm::hessian(const double*, double, double*) const {}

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
  finalize_hessian();
  final_ = true;
}

void Problem::finalize_hessian() {
  hess_rows_.clear();
  hess_cols_.clear();
  hess_slot_.clear();
  hess_missing_.clear();
  std::vector<std::vector<Nz>> per_set;
  auto collect = [&](const std::string& name, bool ok, std::vector<Nz>&& nz) {
    if (!ok && hess_missing_.empty()) hess_missing_ = name;
    for (auto& [r, c] : nz) {
      if (r < 0 || r >= n_ || c < 0 || c >= n_)
        throw std::logic_error(name + ": Hessian entry out of range");
      if (r < c) std::swap(r, c);
    }
    per_set.push_back(std::move(nz));
  };
  for (const auto& c : cons_) {
    std::vector<Nz> nz;
    const bool ok = c->hessian_structure(&nz);
    collect(c->name(), ok, std::move(nz));
  }
  for (const auto& c : costs_) {
    std::vector<Nz> nz;
    const bool ok = c->hessian_structure(&nz);
    collect(c->name(), ok, std::move(nz));
  }
  has_hess_ = hess_missing_.empty();
  if (!has_hess_) return;
  std::vector<Nz> all;
  size_t most = 0;
  for (const auto& s : per_set) {
    all.insert(all.end(), s.begin(), s.end());
    most = std::max(most, s.size());
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  for (const auto& [r, c] : all) hess_rows_.push_back(r), hess_cols_.push_back(c);
  for (const auto& s : per_set) {
    std::vector<int> slot;
    slot.reserve(s.size());
    for (const Nz& e : s)
      slot.push_back(static_cast<int>(std::lower_bound(all.begin(), all.end(), e) - all.begin()));
    hess_slot_.push_back(std::move(slot));
  }
  hess_scratch_.assign(most, 0.0);
}

void Problem::hess_pattern(int* rows, int* cols) const {
  std::copy(hess_rows_.begin(), hess_rows_.end(), rows);
  std::copy(hess_cols_.begin(), hess_cols_.end(), cols);
}

void Problem::hess_values(const double* x, double obj_factor, const double* lambda,
                          double* vals) const {
  if (!has_hess_) throw std::logic_error("hess_values: no exact Hessian (" + hess_missing_ + ")");
  std::fill(vals, vals + hess_rows_.size(), 0.0);
  const size_t nc = cons_.size(), items = nc + costs_.size();
  // Item i (constraint sets, then cost terms): does it add anything at this point?
  auto active = [&](size_t i) {
    if (hess_slot_[i].empty()) return false;
    if (i >= nc) return obj_factor != 0;
    const double* l = lambda + row_off_[i];
    // A set whose multipliers are all 0 adds nothing (Ipopt's checker asks row by row).
    return !std::all_of(l, l + cons_[i]->rows(), [](double v) { return v == 0; });
  };
  auto compute = [&](size_t i, double* out) {
    if (i < nc) cons_[i]->hessian(x, lambda + row_off_[i], out);
    else costs_[i - nc]->hessian(x, obj_factor, out);
  };
  auto scatter = [&](size_t i, const double* part) {
    const std::vector<int>& slot = hess_slot_[i];
    for (size_t e = 0; e < slot.size(); ++e) vals[slot[e]] += part[e];
  };
  if (threads_ == 1) {
    for (size_t i = 0; i < items; ++i)
      if (active(i)) {
        compute(i, hess_scratch_.data());
        scatter(i, hess_scratch_.data());
      }
    return;
  }
  // Parallel: every item into its own buffer (dearest first, by the last call's CPU
  // time), then the same scatter in the same order as above.
  if (hess_part_.size() != items) {
    hess_part_.resize(items);
    for (size_t i = 0; i < items; ++i) hess_part_[i].assign(hess_slot_[i].size(), 0.0);
    hess_cost_.assign(items, 0.0);
  }
  std::vector<size_t> order;
  for (size_t i = 0; i < items; ++i)
    if (active(i)) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return hess_cost_[a] > hess_cost_[b]; });
  parallel_for(threads_, order.size(), [&](size_t k) {
    const size_t i = order[k];
    const double t0 = thread_cpu_s();
    compute(i, hess_part_[i].data());
    hess_cost_[i] = thread_cpu_s() - t0;
  });
  for (size_t i = 0; i < items; ++i)
    if (active(i)) scatter(i, hess_part_[i].data());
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
  // Each set writes its own range of vals: any order, any thread gives the same values.
  parallel_for(threads_, cons_.size(), [&](size_t i) { cons_[i]->jacobian(x, vals + nz_off_[i]); });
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
