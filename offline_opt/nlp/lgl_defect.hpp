// LGL collocation defects (eq. 26) of one step, for one pair (y, dy) = (q, qd) or (qd, qdd)
// of N x 16 node-major blocks: sum_i D_ki y_i - (t_s/2) dy_k = 0, 16 rows per node. Linear in
// y, bilinear in (t_s, dy): exact Jacobian and Hessian below.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <string>
#include <vector>

#include "nlp.hpp"

namespace cosmos::opt {

class LglDefectSet : public ConstraintSet {
 public:
  static constexpr int kW = 16;  // components per node
  LglDefectSet(std::string name, const Eigen::MatrixXd& D, int ts, int y, int dy, double scale)
      : ConstraintSet(std::move(name), static_cast<int>(D.rows()) * kW),
        D_(D), ts_(ts), y_(y), dy_(dy), scale_(scale) {}
  void eval(const double* x, double* g) const override {
    const int n = static_cast<int>(D_.rows());
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < kW; ++j) {
        double s = 0;
        for (int i = 0; i < n; ++i) s += D_(k, i) * x[y_ + kW * i + j];
        *g++ = s - 0.5 * x[ts_] * x[dy_ + kW * k + j];
      }
  }
  void structure(std::vector<Nz>* nz) const override {
    const int n = static_cast<int>(D_.rows());
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < kW; ++j) {
        const int r = kW * k + j;
        for (int i = 0; i < n; ++i) nz->push_back({r, y_ + kW * i + j});
        nz->push_back({r, dy_ + kW * k + j});
        nz->push_back({r, ts_});
      }
  }
  void jacobian(const double* x, double* v) const override {
    const int n = static_cast<int>(D_.rows());
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < kW; ++j) {
        for (int i = 0; i < n; ++i) *v++ = D_(k, i);
        *v++ = -0.5 * x[ts_];
        *v++ = -0.5 * x[dy_ + kW * k + j];
      }
  }
  void row_scale(double* s) const override { std::fill(s, s + rows_, scale_); }
  // Bilinear in (ts, dy): one entry -1/2 per row.
  bool hessian_structure(std::vector<Nz>* nz) const override {
    for (int r = 0; r < rows_; ++r) nz->push_back({dy_ + r, ts_});
    return true;
  }
  void hessian(const double*, const double* lambda, double* v) const override {
    for (int r = 0; r < rows_; ++r) v[r] = -0.5 * lambda[r];
  }

 private:
  Eigen::MatrixXd D_;
  int ts_, y_, dy_;
  double scale_;
};

}  // namespace cosmos::opt
