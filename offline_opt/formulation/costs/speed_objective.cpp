// Ablation (b) of Fig. 6: the mean squared error of the horizontal CoG speed from the
// target, summed with the quadrature weights (cost "speed_mse"), instead of eq. (27).
#include "gait_problem.hpp"

#include "costs/node_quadrature_cost.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

// Horizontal CoG velocity, m/s. In: q, qd (32).
auto com_vx_fn(const dyn::RobotModel* m) {
  return [m](const auto* x, auto* y) {
    y[0] = dyn::com_velocity(*m, load16(x), load16(x + kN))(0);
  };
}

}  // namespace

void GaitProblem::add_speed_objective() {
  using C = decltype(com_vx_fn(&m_));
  p_.add_cost(std::make_unique<NodeQuadratureCost<C>>(
      "speed_mse", com_vx_fn(&m_), DenseNodeHessian<C>{com_vx_fn(&m_)}, this, 1.0, -1,
      g_.speed_mps));
}

}  // namespace cosmos::opt
