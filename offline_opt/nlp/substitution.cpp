#include "substitution.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace cosmos::opt {

double SubstitutionMap::value(int d, const double* x) const {
  const DerivedColumn& c = derived[d];
  double s = 0;
  for (const auto& [col, a] : c.terms) s += a * x[col];
  return std::pow(2.0 / x[c.t], c.power) * s;
}

int SubstitutionMap::support_col(int d, int k) const {
  const DerivedColumn& c = derived[d];
  return k < static_cast<int>(c.terms.size()) ? c.terms[k].first : c.t;
}

void SubstitutionMap::derivatives(int d, const double* x, double zd, double* dz) const {
  const DerivedColumn& c = derived[d];
  const double f = std::pow(2.0 / x[c.t], c.power);
  for (size_t k = 0; k < c.terms.size(); ++k) dz[k] = f * c.terms[k].second;
  dz[c.terms.size()] = -c.power * zd / x[c.t];
}

namespace {

// The full columns one wrapped item reads, and per substituted one where its first
// derivatives go in a per-call array tv (the item's "T values").
class Columns {
 public:
  Columns(const SubstitutionMap* map, std::vector<int> cols) : map_(map), cols_(std::move(cols)) {
    std::sort(cols_.begin(), cols_.end());
    cols_.erase(std::unique(cols_.begin(), cols_.end()), cols_.end());
    for (int c : cols_)
      if (map_->derived_of[c] >= 0) {
        local_of_[c] = static_cast<int>(derived_.size());
        derived_.push_back(c);
        offset_.push_back(tv_size_);
        tv_size_ += map_->support_size(map_->derived_of[c]);
      }
  }
  const SubstitutionMap& map() const { return *map_; }
  int tv_size() const { return tv_size_; }
  // Substituted columns read: their full column, and offset into tv.
  const std::vector<int>& derived() const { return derived_; }
  int offset(int local) const { return offset_[local]; }
  // z[c] for every column read, from reduced x (z has full length).
  void fill(const double* x, double* z) const {
    for (int c : cols_) {
      const int d = map_->derived_of[c];
      z[c] = d < 0 ? x[map_->reduced_of[c]] : map_->value(d, x);
    }
  }
  void t_values(const double* x, const double* z, double* tv) const {
    for (size_t l = 0; l < derived_.size(); ++l)
      map_->derivatives(map_->derived_of[derived_[l]], x, z[derived_[l]], tv + offset_[l]);
  }
  // (reduced column, tv index or -1 for the coefficient 1) of full column c's support.
  std::vector<std::pair<int, int>> support(int c) const {
    const int d = map_->derived_of[c];
    if (d < 0) return {{map_->reduced_of[c], -1}};
    std::vector<std::pair<int, int>> s;
    const int off = offset_[local_of_.at(c)];
    for (int k = 0; k < map_->support_size(d); ++k) s.push_back({map_->support_col(d, k), off + k});
    return s;
  }
  int local(int c) const { return local_of_.at(c); }

 private:
  const SubstitutionMap* map_;
  std::vector<int> cols_, derived_, offset_;
  std::unordered_map<int, int> local_of_;
  int tv_size_ = 0;
};

double tval(const double* tv, int i) { return i < 0 ? 1.0 : tv[i]; }

// Outer pattern entries, deduplicated by key.
class Slots {
 public:
  explicit Slots(long long stride) : stride_(stride) {}
  int of(int r, int c) {
    const long long key = r * stride_ + c;
    auto [it, fresh] = index_.try_emplace(key, static_cast<int>(nz_.size()));
    if (fresh) nz_.push_back({r, c});
    return it->second;
  }
  const std::vector<Nz>& nz() const { return nz_; }

 private:
  long long stride_;
  std::unordered_map<long long, int> index_;
  std::vector<Nz> nz_;
};

// The reduced Hessian of one item from the full one: T^T H T over the inner pattern
// (pairs of full columns), plus g_d d2 z_d / dx2 for every substituted column in curv
// (g_d: the item's first derivative along z_d, weighted).
class HessianMap {
 public:
  HessianMap(const Columns& cols, const std::vector<Nz>& inner, const std::vector<int>& curv)
      : slots_(cols.map().n_reduced) {
    for (size_t e = 0; e < inner.size(); ++e) {
      const auto [a, b] = inner[e];
      const auto sa = cols.support(a), sb = cols.support(b);
      if (a == b) {  // symmetric entry once: u >= v
        for (size_t u = 0; u < sa.size(); ++u)
          for (size_t v = 0; v <= u; ++v) add(int(e), sa[u], sa[v], 1.0);
      } else {
        for (const auto& i : sa)
          for (const auto& j : sb) add(int(e), i, j, i.first == j.first ? 2.0 : 1.0);
      }
    }
    for (int c : curv) {
      const int l = cols.local(c), d = cols.map().derived_of[c];
      const int n = cols.map().support_size(d), t = cols.map().support_col(d, n - 1);
      for (int k = 0; k < n; ++k) {
        const int col = cols.map().support_col(d, k);
        curv_.push_back({slot(t, col), l, cols.offset(l) + k, cols.map().derived[d].power, k == n - 1});
      }
    }
  }
  const std::vector<Nz>& pattern() const { return slots_.nz(); }
  // vals (pattern order) from inner values h, weighted first derivatives g (per local
  // substituted column), the T values tv and reduced x.
  void apply(const double* h, const double* g, const double* tv, const double* x,
             const Columns& cols, double* vals) const {
    std::fill(vals, vals + slots_.nz().size(), 0.0);
    for (const Term& t : terms_) vals[t.slot] += t.factor * h[t.e] * tval(tv, t.ta) * tval(tv, t.tb);
    for (const Curv& c : curv_) {
      const int d = cols.map().derived_of[cols.derived()[c.local]];
      const double tt = x[cols.map().derived[d].t];
      // dz/dt = -p z / t, so d2z/dt2 = p (p+1) z / t^2 = -(p+1)/t dz/dt; and
      // d2z/(dt dx_k) = -p / t dz/dx_k.
      const double w = c.is_t ? -(c.power + 1) / tt * tv[c.tv] : -c.power / tt * tv[c.tv];
      vals[c.slot] += g[c.local] * w;
    }
  }

 private:
  struct Term {
    int slot, e, ta, tb;
    double factor;
  };
  struct Curv {
    int slot, local, tv, power;
    bool is_t;
  };
  int slot(int i, int j) { return slots_.of(std::max(i, j), std::min(i, j)); }
  void add(int e, const std::pair<int, int>& i, const std::pair<int, int>& j, double f) {
    terms_.push_back({slot(i.first, j.first), e, i.second, j.second, f});
  }
  Slots slots_;
  std::vector<Term> terms_;
  std::vector<Curv> curv_;
};

// A constraint set of the full problem, over the reduced variables.
class SubstitutedSet : public ConstraintSet {
 public:
  SubstitutedSet(const ConstraintSet* inner, const SubstitutionMap* map)
      : ConstraintSet(inner->name(), inner->rows()), inner_(inner), cols_(map, read_cols(inner)),
        jslots_(map->n_reduced) {
    inner->structure(&inner_nz_);
    for (size_t e = 0; e < inner_nz_.size(); ++e)
      for (const auto& [c, t] : cols_.support(inner_nz_[e].second))
        jterms_.push_back({jslots_.of(inner_nz_[e].first, c), int(e), t});
    for (size_t l = 0; l < cols_.derived().size(); ++l) dcol_nz_.emplace_back();
    for (size_t e = 0; e < inner_nz_.size(); ++e)
      if (map->derived_of[inner_nz_[e].second] >= 0)
        dcol_nz_[cols_.local(inner_nz_[e].second)].push_back(int(e));
    std::vector<Nz> hnz;
    has_hess_ = inner->hessian_structure(&hnz);
    if (has_hess_) {
      inner_hnz_ = static_cast<int>(hnz.size());
      hess_ = std::make_unique<HessianMap>(cols_, hnz, cols_.derived());
    }
  }
  void bounds(double* lb, double* ub) const override { inner_->bounds(lb, ub); }
  void row_scale(double* s) const override { inner_->row_scale(s); }
  void eval(const double* x, double* g) const override {
    std::vector<double> z(cols_.map().n_full);
    cols_.fill(x, z.data());
    inner_->eval(z.data(), g);
  }
  void structure(std::vector<Nz>* nz) const override {
    nz->insert(nz->end(), jslots_.nz().begin(), jslots_.nz().end());
  }
  void jacobian(const double* x, double* vals) const override {
    std::vector<double> z(cols_.map().n_full), jv(inner_nz_.size()), tv(cols_.tv_size());
    cols_.fill(x, z.data());
    inner_->jacobian(z.data(), jv.data());
    cols_.t_values(x, z.data(), tv.data());
    std::fill(vals, vals + jslots_.nz().size(), 0.0);
    for (const JTerm& t : jterms_) vals[t.slot] += jv[t.e] * tval(tv.data(), t.t);
  }
  bool hessian_structure(std::vector<Nz>* nz) const override {
    if (!has_hess_) return false;
    nz->insert(nz->end(), hess_->pattern().begin(), hess_->pattern().end());
    return true;
  }
  void hessian(const double* x, const double* lambda, double* vals) const override {
    std::vector<double> z(cols_.map().n_full), hv(inner_hnz_), tv(cols_.tv_size());
    std::vector<double> g(cols_.derived().size(), 0.0);
    cols_.fill(x, z.data());
    inner_->hessian(z.data(), lambda, hv.data());
    cols_.t_values(x, z.data(), tv.data());
    if (!g.empty()) {  // lambda . dg/dz_d for the substituted columns
      std::vector<double> jv(inner_nz_.size());
      inner_->jacobian(z.data(), jv.data());
      for (size_t l = 0; l < g.size(); ++l)
        for (int e : dcol_nz_[l]) g[l] += lambda[inner_nz_[e].first] * jv[e];
    }
    hess_->apply(hv.data(), g.data(), tv.data(), x, cols_, vals);
  }

 private:
  static std::vector<int> read_cols(const ConstraintSet* s) {
    std::vector<Nz> nz;
    s->structure(&nz);
    std::vector<int> c;
    for (const auto& e : nz) c.push_back(e.second);
    return c;
  }
  struct JTerm {
    int slot, e, t;
  };
  const ConstraintSet* inner_;
  Columns cols_;
  std::vector<Nz> inner_nz_;
  Slots jslots_;
  std::vector<JTerm> jterms_;
  std::vector<std::vector<int>> dcol_nz_;  // local substituted column -> its inner entries
  bool has_hess_ = false;
  int inner_hnz_ = 0;
  std::unique_ptr<HessianMap> hess_;
};

// A cost term of the full problem over the reduced variables. It may read any column, so
// the whole z is filled; its substituted columns with curvature are those in its Hessian
// pattern (a term linear in a substituted column would have none: rejected at build).
class SubstitutedCost : public CostTerm {
 public:
  SubstitutedCost(const CostTerm* inner, const SubstitutionMap* map, const double* z_probe)
      : CostTerm(inner->name()), inner_(inner), cols_(map, all_cols(map->n_full)) {
    std::vector<Nz> hnz;
    has_hess_ = inner->hessian_structure(&hnz);
    if (!has_hess_) return;
    inner_hnz_ = static_cast<int>(hnz.size());
    std::vector<char> curved(map->n_full, 0);
    for (const auto& [a, b] : hnz) curved[a] = curved[b] = 1;
    std::vector<double> gz(map->n_full, 0.0);
    inner->add_gradient(z_probe, gz.data());
    for (int c : cols_.derived()) {
      if (curved[c]) curv_.push_back(c);
      else if (gz[c] != 0)
        throw std::logic_error(name() + ": linear in a substituted column (no curvature term)");
    }
    hess_ = std::make_unique<HessianMap>(cols_, hnz, curv_);
  }
  double value(const double* x) const override {
    std::vector<double> z(cols_.map().n_full);
    cols_.fill(x, z.data());
    return inner_->value(z.data());
  }
  void add_gradient(const double* x, double* grad) const override {
    std::vector<double> z(cols_.map().n_full), gz(cols_.map().n_full, 0.0), tv(cols_.tv_size());
    cols_.fill(x, z.data());
    inner_->add_gradient(z.data(), gz.data());
    cols_.t_values(x, z.data(), tv.data());
    const SubstitutionMap& m = cols_.map();
    for (int c = 0; c < m.n_full; ++c) {
      if (gz[c] == 0) continue;
      for (const auto& [r, t] : cols_.support(c)) grad[r] += gz[c] * tval(tv.data(), t);
    }
  }
  bool hessian_structure(std::vector<Nz>* nz) const override {
    if (!has_hess_) return false;
    nz->insert(nz->end(), hess_->pattern().begin(), hess_->pattern().end());
    return true;
  }
  void hessian(const double* x, double factor, double* vals) const override {
    const SubstitutionMap& m = cols_.map();
    std::vector<double> z(m.n_full), hv(inner_hnz_), tv(cols_.tv_size()), gz(m.n_full, 0.0);
    cols_.fill(x, z.data());
    inner_->hessian(z.data(), factor, hv.data());
    cols_.t_values(x, z.data(), tv.data());
    std::vector<double> g(cols_.derived().size(), 0.0);
    if (!curv_.empty()) {
      inner_->add_gradient(z.data(), gz.data());
      for (int c : curv_) g[cols_.local(c)] = factor * gz[c];
    }
    hess_->apply(hv.data(), g.data(), tv.data(), x, cols_, vals);
  }

 private:
  static std::vector<int> all_cols(int n) {
    std::vector<int> c(n);
    for (int i = 0; i < n; ++i) c[i] = i;
    return c;
  }
  const CostTerm* inner_;
  Columns cols_;
  std::vector<int> curv_;
  bool has_hess_ = false;
  int inner_hnz_ = 0;
  std::unique_ptr<HessianMap> hess_;
};

// Rows z[col] in [lb, ub] over full columns (a substituted set's bounds, before wrapping).
class ColumnRows : public ConstraintSet {
 public:
  ColumnRows(std::string name, std::vector<int> cols, std::vector<double> lb, std::vector<double> ub,
             std::vector<double> scale)
      : ConstraintSet(std::move(name), static_cast<int>(cols.size())), cols_(std::move(cols)),
        lb_(std::move(lb)), ub_(std::move(ub)), scale_(std::move(scale)) {}
  void bounds(double* lb, double* ub) const override {
    std::copy(lb_.begin(), lb_.end(), lb);
    std::copy(ub_.begin(), ub_.end(), ub);
  }
  void row_scale(double* s) const override { std::copy(scale_.begin(), scale_.end(), s); }
  void eval(const double* z, double* g) const override {
    for (size_t r = 0; r < cols_.size(); ++r) g[r] = z[cols_[r]];
  }
  void structure(std::vector<Nz>* nz) const override {
    for (size_t r = 0; r < cols_.size(); ++r) nz->push_back({int(r), cols_[r]});
  }
  void jacobian(const double*, double* v) const override { std::fill_n(v, cols_.size(), 1.0); }
  bool hessian_structure(std::vector<Nz>*) const override { return true; }

 private:
  std::vector<int> cols_;
  std::vector<double> lb_, ub_, scale_;
};

}  // namespace

ReducedProblem::ReducedProblem(
    const Problem& full,
    const std::vector<std::pair<std::string, std::vector<DerivedColumn>>>& substituted,
    const std::vector<std::string>& dropped)
    : full_(full), map_(std::make_shared<SubstitutionMap>()) {
  SubstitutionMap& m = *map_;
  m.n_full = full.n();
  m.derived_of.assign(m.n_full, -1);
  m.reduced_of.assign(m.n_full, -1);
  for (const auto& [set, cols] : substituted) {
    const VarSet& v = full.var(set);
    if (static_cast<int>(cols.size()) != v.n)
      throw std::logic_error("substitution of " + set + ": one column per entry needed");
    for (int j = 0; j < v.n; ++j) {
      m.derived_of[v.offset + j] = static_cast<int>(m.derived.size());
      m.derived.push_back(cols[j]);
    }
  }
  for (const VarSet& v : full.var_sets()) {
    if (m.derived_of[v.offset] >= 0) continue;
    p_.add_variables(v.name, v.lb, v.ub, v.x0, v.scale);
    for (int j = 0; j < v.n; ++j) m.reduced_of[v.offset + j] = m.n_reduced++;
  }
  for (DerivedColumn& d : m.derived) {  // full -> reduced column indices
    auto kept = [&](int c) {
      if (c < 0 || c >= m.n_full || m.reduced_of[c] < 0)
        throw std::logic_error("a substituted column depends on a substituted column");
      return m.reduced_of[c];
    };
    d.t = kept(d.t);
    for (auto& term : d.terms) term.first = kept(term.first);
  }
  std::vector<const ConstraintSet*> drop;
  const auto& sets = full.constraint_sets();
  for (size_t i = 0; i < sets.size(); ++i) {
    if (std::find(dropped.begin(), dropped.end(), sets[i]->name()) != dropped.end()) {
      drop.push_back(sets[i].get());
      continue;
    }
    p_.add_constraint(std::make_unique<SubstitutedSet>(sets[i].get(), map_.get()));
    for (int r = 0; r < sets[i]->rows(); ++r) {
      full_row_of_.push_back(full.row_offset(i) + r);
      bound_col_of_.push_back(-1);
    }
  }
  for (const auto& [set, cols] : substituted) {
    const VarSet& v = full.var(set);
    std::vector<int> c;
    std::vector<double> lb, ub, sc;
    for (int j = 0; j < v.n; ++j) {
      if (v.lb(j) <= -kInf && v.ub(j) >= kInf) continue;
      c.push_back(v.offset + j), lb.push_back(v.lb(j)), ub.push_back(v.ub(j)), sc.push_back(v.scale(j));
    }
    if (c.empty()) continue;
    for (int col : c) full_row_of_.push_back(-1), bound_col_of_.push_back(col);
    bounds_.push_back(std::make_unique<ColumnRows>("bounds:" + set, c, lb, ub, sc));
    p_.add_constraint(std::make_unique<SubstitutedSet>(bounds_.back().get(), map_.get()));
  }
  Eigen::VectorXd z0(m.n_full);
  full.initial_guess(z0.data());
  for (const auto& c : full.cost_terms())
    p_.add_cost(std::make_unique<SubstitutedCost>(c.get(), map_.get(), z0.data()));
  p_.finalize();
  // The dropped sets must hold for any reduced x: check at a perturbed start.
  Eigen::VectorXd x = reduce(z0), s(p_.n());
  p_.var_scale(s.data());
  for (int i = 0; i < p_.n(); ++i) x(i) += 0.01 * s(i) * std::sin(1.3 * i + 0.7);
  const Eigen::VectorXd z = expand(x);
  for (const ConstraintSet* c : drop) {
    std::vector<double> g(c->rows()), sc(c->rows());
    c->eval(z.data(), g.data());
    c->row_scale(sc.data());
    for (int r = 0; r < c->rows(); ++r)
      if (!(std::abs(g[r]) <= 1e-9 * sc[r]))
        throw std::logic_error(c->name() + ": not satisfied identically by the substitution");
  }
}

Eigen::VectorXd ReducedProblem::expand(const Eigen::VectorXd& x) const {
  const SubstitutionMap& m = *map_;
  Eigen::VectorXd z(m.n_full);
  for (int c = 0; c < m.n_full; ++c)
    z(c) = m.derived_of[c] < 0 ? x(m.reduced_of[c]) : m.value(m.derived_of[c], x.data());
  return z;
}

Eigen::VectorXd ReducedProblem::reduce(const Eigen::VectorXd& z) const {
  const SubstitutionMap& m = *map_;
  Eigen::VectorXd x(m.n_reduced);
  for (int c = 0; c < m.n_full; ++c)
    if (m.reduced_of[c] >= 0) x(m.reduced_of[c]) = z(c);
  return x;
}

void ReducedProblem::reduce_duals(const Eigen::VectorXd& zl, const Eigen::VectorXd& zu,
                                  const Eigen::VectorXd& lam, Eigen::VectorXd* rzl,
                                  Eigen::VectorXd* rzu, Eigen::VectorXd* rlam) const {
  *rzl = reduce(zl);
  *rzu = reduce(zu);
  rlam->resize(p_.m());
  for (int r = 0; r < p_.m(); ++r) {
    const int c = bound_col_of_[r];
    (*rlam)(r) = c < 0 ? lam(full_row_of_[r]) : zu(c) - zl(c);
  }
}

void ReducedProblem::expand_duals(const Eigen::VectorXd& rzl, const Eigen::VectorXd& rzu,
                                  const Eigen::VectorXd& rlam, Eigen::VectorXd* zl,
                                  Eigen::VectorXd* zu, Eigen::VectorXd* lam) const {
  const SubstitutionMap& m = *map_;
  zl->setZero(m.n_full);
  zu->setZero(m.n_full);
  lam->setZero(full_.m());
  for (int c = 0; c < m.n_full; ++c)
    if (m.reduced_of[c] >= 0) (*zl)(c) = rzl(m.reduced_of[c]), (*zu)(c) = rzu(m.reduced_of[c]);
  for (int r = 0; r < p_.m(); ++r) {
    const int c = bound_col_of_[r];
    if (c < 0) {
      (*lam)(full_row_of_[r]) = rlam(r);
    } else {
      (*zl)(c) = std::max(0.0, -rlam(r));
      (*zu)(c) = std::max(0.0, rlam(r));
    }
  }
}

}  // namespace cosmos::opt
