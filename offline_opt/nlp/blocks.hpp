// Constraint sets made of small dense per-node blocks. Each block reads NX
// decision variables (any columns) and writes NY rows; its function is written
// once as a generic callable  f(const S* x, S* y)  and differentiated exactly
// with the dynamics library's forward-mode dual numbers (cosmos/dyn/autodiff.hpp).
//
// Second derivatives (Ipopt's exact Hessian) come from second-order forward mode
// (cosmos/dyn/hessian.hpp) on the block's nonlinear inputs, in passes: one Dual2<G> pass
// per list of G inputs (the others held), which yields every second derivative among
// those G. Two template parameters and the pass lists say where the block is cheaper than
// a dense NX x NX Hessian; the unit tests check every claim against central differences
// of the exact Jacobian (entries outside the pattern included):
//   K: f is affine in inputs [K, NX) for fixed inputs [0, K) (e.g. the impulse in the
//      impact map); their mixed second derivatives with [0, K) are exact differences of
//      first-order duals, and among themselves they have none.
//   G, passes: every input pair in [0, K) with a nonzero second derivative lies together
//      in at least one pass of G inputs. By default [0, K) is split into K / G consecutive groups
//      (e.g. KE(end) - KE(start)); set_passes() gives sparser plans, e.g. one pass per leg
//      (the robot's two legs meet only through the torso) without the base position
//      (nothing here is curved in it).
#pragma once

#include <cosmos/dyn/autodiff.hpp>
#include <cosmos/dyn/hessian.hpp>

#include <algorithm>
#include <array>
#include <memory>
#include <stdexcept>
#include <vector>

#include "nlp.hpp"

namespace cosmos::opt {

// The input pairs each Hessian pass owns: a pair computed by an earlier pass is not
// written again, so every entry of the pattern has exactly one writer.
template <int P>
class HessianPlan {
 public:
  using Pass = std::array<int, P>;
  // Consecutive groups of P inputs covering [0, k) (k a multiple of P).
  static HessianPlan groups(int k) {
    if (k % P) throw std::logic_error("HessianPlan::groups: the group size does not divide the inputs");
    std::vector<Pass> passes;
    for (int g0 = 0; g0 + P <= k; g0 += P) {
      Pass a;
      for (int i = 0; i < P; ++i) a[i] = g0 + i;
      passes.push_back(a);
    }
    return HessianPlan(std::move(passes));
  }
  explicit HessianPlan(std::vector<Pass> passes) : passes_(std::move(passes)) {
    for (const Pass& a : passes_) {
      std::vector<int> owned;  // packed Dual2<P> indices this pass writes
      for (int i = 0; i < P; ++i)
        for (int j = 0; j <= i; ++j) {
          if (i != j && a[i] == a[j]) throw std::logic_error("a Hessian pass lists an input twice");
          const std::pair<int, int> e{std::max(a[i], a[j]), std::min(a[i], a[j])};
          if (std::find(pairs_.begin(), pairs_.end(), e) != pairs_.end()) continue;
          pairs_.push_back(e);
          owned.push_back(i * (i + 1) / 2 + j);
        }
      owned_.push_back(std::move(owned));
    }
  }
  int max_input() const {
    int m = -1;
    for (const Pass& a : passes_) m = std::max(m, *std::max_element(a.begin(), a.end()));
    return m;
  }
  // (row, col) block-input pairs, row >= col, in the order values() writes them.
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  // Writes pairs().size() values of d2 (w . f) at in (NX inputs): one Dual2<P> pass each.
  template <int NX, int NY, class F>
  double* values(const F& f, const double* in, const double* w, double* vals) const {
    constexpr int kH = P * (P + 1) / 2;
    double sub[P], out[NY], hp[kH];
    for (size_t p = 0; p < passes_.size(); ++p) {
      const Pass& a = passes_[p];
      auto pass = [&](const auto* xs, auto* y) {
        using S = std::decay_t<decltype(*xs)>;
        S full[NX];
        for (int i = 0; i < NX; ++i) full[i] = S(in[i]);
        for (int i = 0; i < P; ++i) full[a[i]] = xs[i];
        f(static_cast<const S*>(full), y);
      };
      for (int i = 0; i < P; ++i) sub[i] = in[a[i]];
      dyn::value_and_weighted_hessian<P, NY>(pass, sub, w, out, hp);
      for (int t : owned_[p]) *vals++ = hp[t];
    }
    return vals;
  }

 private:
  std::vector<Pass> passes_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<std::vector<int>> owned_;
};

template <int NX, int NY, class F, int G = NX, int K = NX>
class BlockSet : public ConstraintSet {
  static_assert(K >= 1 && K <= NX && G >= 1 && G <= K, "bad Hessian partition");

 public:
  using Cols = std::array<int, NX>;
  using Rows = std::array<double, NY>;

  explicit BlockSet(std::string name)
      : ConstraintSet(std::move(name), 0),
        plan_(K % G == 0 ? HessianPlan<G>::groups(K) : HessianPlan<G>({})) {}
  // Replaces the default consecutive groups (see the file comment); inputs in [0, K).
  void set_passes(std::vector<std::array<int, G>> passes) {
    HessianPlan<G> plan(std::move(passes));
    if (plan.max_input() >= K) throw std::logic_error(name_ + ": a Hessian pass reads an affine input");
    plan_ = std::move(plan);
  }

  // Adds one block reading x[cols] with row bounds [lb, ub] and row scales.
  void add(const Cols& cols, F f, const Rows& lb, const Rows& ub, const Rows& scale) {
    for (int i = 0; i < NX; ++i)  // the Hessian pattern assumes distinct inputs
      for (int j = 0; j < i; ++j)
        if (cols[i] == cols[j]) throw std::logic_error(name_ + ": a block reads a column twice");
    blocks_.push_back({cols, std::move(f), lb, ub, scale});
    rows_ += NY;
  }
  // Convenience: equality rows (= 0) with one scale.
  void add_eq(const Cols& cols, F f, double scale) {
    Rows z{}, s{};
    s.fill(scale);
    add(cols, std::move(f), z, z, s);
  }
  int blocks() const { return static_cast<int>(blocks_.size()); }

  void bounds(double* lb, double* ub) const override {
    for (const auto& b : blocks_)
      for (int r = 0; r < NY; ++r) *lb++ = b.lb[r], *ub++ = b.ub[r];
  }
  void row_scale(double* s) const override {
    for (const auto& b : blocks_)
      for (int r = 0; r < NY; ++r) *s++ = b.scale[r];
  }
  void eval(const double* x, double* g) const override {
    double in[NX];
    for (const auto& b : blocks_) {
      for (int i = 0; i < NX; ++i) in[i] = x[b.cols[i]];
      b.f(static_cast<const double*>(in), g);
      g += NY;
    }
  }
  void structure(std::vector<Nz>* nz) const override {
    int row = 0;
    for (const auto& b : blocks_) {
      for (int r = 0; r < NY; ++r)
        for (int i = 0; i < NX; ++i) nz->push_back({row + r, b.cols[i]});
      row += NY;
    }
  }
  // Values row-major per block, the order structure() gives.
  void jacobian(const double* x, double* vals) const override {
    double in[NX], out[NY];
    for (const auto& b : blocks_) {
      for (int i = 0; i < NX; ++i) in[i] = x[b.cols[i]];
      dyn::value_and_jacobian<NX, NY>(b.f, in, out, vals);
      vals += NX * NY;
    }
  }

  // Per block: the plan's pairs, then tail x head (see the file comment).
  bool hessian_structure(std::vector<Nz>* nz) const override {
    if (plan_.pairs().empty()) throw std::logic_error(name_ + ": G does not divide K: set_passes() first");
    for (const auto& b : blocks_) {
      for (const auto& [i, j] : plan_.pairs()) nz->push_back({b.cols[i], b.cols[j]});
      for (int t = K; t < NX; ++t)
        for (int i = 0; i < K; ++i) nz->push_back({b.cols[t], b.cols[i]});
    }
    return true;
  }
  void hessian(const double* x, const double* lambda, double* vals) const override {
    double in[NX];
    const int per_block = static_cast<int>(plan_.pairs().size()) + (NX - K) * K;
    for (const auto& b : blocks_) {
      if (std::all_of(lambda, lambda + NY, [](double v) { return v == 0; })) {
        vals = std::fill_n(vals, per_block, 0.0);  // no weight: skip the AD pass
        lambda += NY;
        continue;
      }
      for (int i = 0; i < NX; ++i) in[i] = x[b.cols[i]];
      vals = plan_.template values<NX, NY>(b.f, in, lambda, vals);
      if constexpr (K < NX) vals = tail_cross(b, in, lambda, vals);
      lambda += NY;
    }
  }

 protected:
  struct Block {
    Cols cols;
    F f;
    Rows lb, ub, scale;
  };
  std::vector<Block> blocks_;
  HessianPlan<G> plan_;

 private:
  // d/dhead of dL/dtail_t, with dL/dtail_t(head) = L(head, e_t) - L(head, 0) exactly since
  // f is affine in the tail: first-order duals over the head, one pass per tail input.
  double* tail_cross(const Block& b, const double* in, const double* lambda, double* vals) const {
    double jac[NY * K], base[K], out[NY];
    auto grad_of_L = [&](int t, double* grad) {  // t = -1: tail all zero
      auto head = [&](const auto* xs, auto* y) {
        using S = std::decay_t<decltype(*xs)>;
        S full[NX];
        for (int i = 0; i < K; ++i) full[i] = xs[i];
        for (int i = K; i < NX; ++i) full[i] = S(i == t ? 1.0 : 0.0);
        b.f(static_cast<const S*>(full), y);
      };
      dyn::value_and_jacobian<K, NY>(head, in, out, jac);
      for (int i = 0; i < K; ++i) {
        double s = 0;
        for (int r = 0; r < NY; ++r) s += lambda[r] * jac[r * K + i];
        grad[i] = s;
      }
    };
    grad_of_L(-1, base);
    for (int t = K; t < NX; ++t) {
      grad_of_L(t, vals);
      for (int i = 0; i < K; ++i) vals[i] -= base[i];
      vals += K;
    }
    return vals;
  }
};

// Builds a BlockSet whose function type is deduced from a prototype callable
// (G, K: the Hessian partition, see the file comment).
template <int NX, int NY, int G = NX, int K = NX, class F>
std::unique_ptr<BlockSet<NX, NY, F, G, K>> make_block_set(const std::string& name, const F&) {
  return std::make_unique<BlockSet<NX, NY, F, G, K>>(name);
}

// Concatenates column index ranges into one fixed-size array.
template <int NX>
std::array<int, NX> cols_of(std::initializer_list<std::pair<int, int>> ranges) {
  std::array<int, NX> c{};
  int k = 0;
  for (const auto& [first, count] : ranges)
    for (int i = 0; i < count; ++i) c[k++] = first + i;
  return c;
}

}  // namespace cosmos::opt
