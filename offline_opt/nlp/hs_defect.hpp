// Hermite-Simpson collocation defects (separated form) of one step, for one pair
// (y, dy) = (q, qd) or (qd, qdd) of N x 16 node-major blocks. Nodes 2i, 2i+1, 2i+2 are
// interval i's knot, midpoint and knot (uniform in tau, transcription.hpp). Per interval,
// with h = t_s dtau / 2 the interval's duration, the textbook rows
//   Simpson:  y_{k+2} - y_k - h/6 (dy_k + 4 dy_{k+1} + dy_{k+2}) = 0
//   Hermite:  y_{k+1} - (y_k + y_{k+2})/2 - h/8 (dy_k - dy_{k+2}) = 0
// are divided by dtau, so that like the LGL rows (D y = t_s/2 dy) they are in units of
// dy/dtau and take the same row scales. Linear in y, bilinear in (t_s, dy): exact
// Jacobian and Hessian below. Rows: interval-major, 16 Simpson rows then 16 Hermite rows.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "nlp.hpp"

namespace cosmos::opt {

class HsDefectSet : public ConstraintSet {
 public:
  static constexpr int kW = 16;  // components per node
  // n: nodes (odd >= 3); dtau: interval length in tau; ts, y, dy: column offsets.
  HsDefectSet(std::string name, int n, double dtau, int ts, int y, int dy, double scale)
      : ConstraintSet(std::move(name), (n - 1) * kW), n_(n), dt_(dtau), ts_(ts), y_(y), dy_(dy),
        scale_(scale) {
    if (n < 3 || n % 2 == 0) throw std::logic_error(name_ + ": HS needs an odd node count >= 3");
  }
  void eval(const double* x, double* g) const override {
    const double c = 0.5 * x[ts_];
    for (int i = 0; i < intervals(); ++i) {
      for (int j = 0; j < kW; ++j)
        *g++ = (Y(x, 2 * i + 2, j) - Y(x, 2 * i, j)) / dt_ -
               c * (dY(x, 2 * i, j) + 4 * dY(x, 2 * i + 1, j) + dY(x, 2 * i + 2, j)) / 6;
      for (int j = 0; j < kW; ++j)
        *g++ = (Y(x, 2 * i + 1, j) - 0.5 * (Y(x, 2 * i, j) + Y(x, 2 * i + 2, j))) / dt_ -
               c * (dY(x, 2 * i, j) - dY(x, 2 * i + 2, j)) / 8;
    }
  }
  // Per Simpson row: y_k, y_k+2, dy_k, dy_k+1, dy_k+2, ts; per Hermite row: y_k, y_k+1,
  // y_k+2, dy_k, dy_k+2, ts.
  void structure(std::vector<Nz>* nz) const override {
    int r = 0;
    for (int i = 0; i < intervals(); ++i) {
      const int k = 2 * i;
      for (int j = 0; j < kW; ++j, ++r)
        for (int c : {col(y_, k, j), col(y_, k + 2, j), col(dy_, k, j), col(dy_, k + 1, j),
                      col(dy_, k + 2, j), ts_})
          nz->push_back({r, c});
      for (int j = 0; j < kW; ++j, ++r)
        for (int c : {col(y_, k, j), col(y_, k + 1, j), col(y_, k + 2, j), col(dy_, k, j),
                      col(dy_, k + 2, j), ts_})
          nz->push_back({r, c});
    }
  }
  void jacobian(const double* x, double* v) const override {
    const double c = 0.5 * x[ts_];
    for (int i = 0; i < intervals(); ++i) {
      for (int j = 0; j < kW; ++j) {
        const double sum = dY(x, 2 * i, j) + 4 * dY(x, 2 * i + 1, j) + dY(x, 2 * i + 2, j);
        for (double e : {-1 / dt_, 1 / dt_, -c / 6, -4 * c / 6, -c / 6, -0.5 * sum / 6}) *v++ = e;
      }
      for (int j = 0; j < kW; ++j) {
        const double dif = dY(x, 2 * i, j) - dY(x, 2 * i + 2, j);
        for (double e : {-0.5 / dt_, 1 / dt_, -0.5 / dt_, -c / 8, c / 8, -0.5 * dif / 8}) *v++ = e;
      }
    }
  }
  void row_scale(double* s) const override { std::fill(s, s + rows_, scale_); }
  // Bilinear in (ts, dy): one entry (dy_node_j, ts) per node and component, summing the
  // coefficients of every row that reads that dy.
  bool hessian_structure(std::vector<Nz>* nz) const override {
    for (int r = 0; r < n_ * kW; ++r) nz->push_back({dy_ + r, ts_});
    return true;
  }
  void hessian(const double*, const double* lambda, double* v) const override {
    std::fill(v, v + n_ * kW, 0.0);
    for (int i = 0; i < intervals(); ++i) {
      const int k = 2 * i;
      for (int j = 0; j < kW; ++j) {
        const double ls = lambda[2 * kW * i + j], lh = lambda[2 * kW * i + kW + j];
        v[kW * k + j] += -0.5 * (ls / 6 + lh / 8);
        v[kW * (k + 1) + j] += -0.5 * (4 * ls / 6);
        v[kW * (k + 2) + j] += -0.5 * (ls / 6 - lh / 8);
      }
    }
  }

 private:
  int intervals() const { return (n_ - 1) / 2; }
  static int col(int base, int node, int j) { return base + kW * node + j; }
  double Y(const double* x, int node, int j) const { return x[col(y_, node, j)]; }
  double dY(const double* x, int node, int j) const { return x[col(dy_, node, j)]; }
  int n_;
  double dt_;
  int ts_, y_, dy_;
  double scale_;
};

}  // namespace cosmos::opt
