// The regulariser added to the objective (README: deviation 9; the energy objective alone
// leaves a large null space free). One quadratic form per step and joint,
//   weight * sum_s sum_j v_sj^T M v_sj,   v_sj = that joint's N node values in step s,
// chosen by the formulation key `regularizer`:
//   "torque"             v = u_j,            M = W          (sum_k w_k u_k^2)
//   "torque_rate"        v = u_j,            M = D^T W D    (sum_k w_k (du/dtau)_k^2)
//   "joint_acceleration" v = q̈ of joint j,   M = W          (sum_k w_k q̈_k^2)
// W = diag(quadrature weights), D the transcription's differentiation operator (LGL: the
// differentiation matrix, so the form is the exact integral of (du/dtau)^2 over the step).
// None carries the t_s/2 of eq. (27): the value is per step, not per second (README
// "The step time"). The Hessian is constant.
#include "gait_problem.hpp"

#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

class QuadraticRegularizer : public CostTerm {
 public:
  QuadraticRegularizer(const GaitProblem* gp, double weight, const std::string& kind)
      : CostTerm("regularizer"), gp_(gp), w_(weight) {
    const Transcription& tr = gp->transcription();
    const int N = gp->nodes();
    const Eigen::MatrixXd W = tr.w.asDiagonal();
    M_ = kind == "torque_rate" ? Eigen::MatrixXd(tr.D.transpose() * W * tr.D) : W;
    acc_ = kind == "joint_acceleration";
    for (int k = 0; k < N; ++k)
      for (int l = 0; l <= k; ++l)
        if (M_(k, l) != 0.0) pairs_.push_back({k, l});
  }
  double value(const double* x) const override {
    double sum = 0;
    for (int s = 0; s < gp_->steps(); ++s)
      for (int j = 0; j < kU; ++j) {
        const Eigen::VectorXd v = node_values(x, s, j);
        sum += v.dot(M_ * v);
      }
    return w_ * sum;
  }
  void add_gradient(const double* x, double* grad) const override {
    for (int s = 0; s < gp_->steps(); ++s)
      for (int j = 0; j < kU; ++j) {
        const Eigen::VectorXd g = 2 * w_ * (M_ * node_values(x, s, j));
        for (int k = 0; k < gp_->nodes(); ++k) grad[col(s, j, k)] += g(k);
      }
  }
  bool hessian_structure(std::vector<Nz>* nz) const override {
    for (int s = 0; s < gp_->steps(); ++s)
      for (int j = 0; j < kU; ++j)
        for (const auto& [k, l] : pairs_) nz->push_back({col(s, j, k), col(s, j, l)});
    return true;
  }
  void hessian(const double*, double factor, double* v) const override {
    for (int s = 0; s < gp_->steps(); ++s)
      for (int j = 0; j < kU; ++j)
        for (const auto& [k, l] : pairs_) *v++ = 2 * factor * w_ * M_(k, l);
  }

 private:
  int col(int s, int j, int k) const {
    const StepIndex& si = gp_->step(s);
    return acc_ ? si.qdd + kN * k + dyn::kLegOffset + j : si.u + kU * k + j;
  }
  Eigen::VectorXd node_values(const double* x, int s, int j) const {
    Eigen::VectorXd v(gp_->nodes());
    for (int k = 0; k < gp_->nodes(); ++k) v(k) = x[col(s, j, k)];
    return v;
  }
  const GaitProblem* gp_;
  double w_;
  Eigen::MatrixXd M_;
  bool acc_ = false;
  std::vector<std::pair<int, int>> pairs_;  // (k, l), l <= k, M_(k, l) != 0
};

}  // namespace

void GaitProblem::add_regularizer() {
  p_.add_cost(std::make_unique<QuadraticRegularizer>(this, g_.f.regularizer_weight, g_.f.regularizer));
}

}  // namespace cosmos::opt
