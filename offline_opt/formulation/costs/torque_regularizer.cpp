// A small torque regulariser added to the objective (README: deviation from the paper; the
// energy objective alone leaves the torques' null space free): weight sum_s sum_k w_k |u_sk|^2.
#include "gait_problem.hpp"

#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

class TorqueRegularizer : public CostTerm {
 public:
  TorqueRegularizer(const GaitProblem* gp, double weight)
      : CostTerm("torque_regularizer"), gp_(gp), w_(weight) {}
  double value(const double* x) const override {
    double sum = 0;
    for (int s = 0; s < gp_->steps(); ++s)
      for (int k = 0; k < gp_->nodes(); ++k)
        for (int j = 0; j < kU; ++j) {
          const double u = x[gp_->step(s).u + kU * k + j];
          sum += gp_->transcription().w(k) * u * u;
        }
    return w_ * sum;
  }
  void add_gradient(const double* x, double* grad) const override {
    for (int s = 0; s < gp_->steps(); ++s)
      for (int k = 0; k < gp_->nodes(); ++k)
        for (int j = 0; j < kU; ++j) {
          const int c = gp_->step(s).u + kU * k + j;
          grad[c] += 2 * w_ * gp_->transcription().w(k) * x[c];
        }
  }
  bool hessian_structure(std::vector<Nz>* nz) const override {
    for (int s = 0; s < gp_->steps(); ++s)
      for (int c = 0; c < gp_->nodes() * kU; ++c) nz->push_back({gp_->step(s).u + c, gp_->step(s).u + c});
    return true;
  }
  void hessian(const double*, double factor, double* v) const override {
    for (int s = 0; s < gp_->steps(); ++s)
      for (int k = 0; k < gp_->nodes(); ++k)
        for (int j = 0; j < kU; ++j) *v++ = 2 * factor * w_ * gp_->transcription().w(k);
  }

 private:
  const GaitProblem* gp_;
  double w_;
};

}  // namespace

void GaitProblem::add_torque_regularizer() {
  p_.add_cost(std::make_unique<TorqueRegularizer>(this, g_.f.torque_regularizer));
}

}  // namespace cosmos::opt
