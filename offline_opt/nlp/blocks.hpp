// Constraint sets made of small dense per-node blocks. Each block reads NX
// decision variables (any columns) and writes NY rows; its function is written
// once as a generic callable  f(const S* x, S* y)  and differentiated exactly
// with the dynamics library's forward-mode dual numbers (cosmos/dyn/autodiff.hpp).
#pragma once

#include <cosmos/dyn/autodiff.hpp>

#include <array>
#include <memory>
#include <stdexcept>
#include <vector>

#include "nlp.hpp"

namespace cosmos::opt {

template <int NX, int NY, class F>
class BlockSet : public ConstraintSet {
 public:
  using Cols = std::array<int, NX>;
  using Rows = std::array<double, NY>;

  explicit BlockSet(std::string name) : ConstraintSet(std::move(name), 0) {}

  // Adds one block reading x[cols] with row bounds [lb, ub] and row scales.
  void add(const Cols& cols, F f, const Rows& lb, const Rows& ub, const Rows& scale) {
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

 protected:
  struct Block {
    Cols cols;
    F f;
    Rows lb, ub, scale;
  };
  std::vector<Block> blocks_;
};

// Builds a BlockSet whose function type is deduced from a prototype callable.
template <int NX, int NY, class F>
std::unique_ptr<BlockSet<NX, NY, F>> make_block_set(const std::string& name, const F&) {
  return std::make_unique<BlockSet<NX, NY, F>>(name);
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
