// pinned_dynamics_residual_jacobian: forward-mode AD on (q, q̇) only, exact linear blocks
// for the rest (they do not depend on q̈, u, λ).
#include "cosmos/dyn/defect.hpp"

#include "cosmos/dyn/autodiff.hpp"
#include "cosmos/dyn/autodiff_eigen.hpp"

namespace cosmos {
namespace dyn {

void pinned_dynamics_residual_jacobian(const RobotModel& m, const double* q, const double* qd,
                                       const double* qdd, const double* u,
                                       const double* lambda, SiteId stance, double* r,
                                       double* jac) {
  constexpr int kNqv = 2 * kNv;  // differentiated columns: q then q̇
  constexpr int kRows = kPinnedResidualRows, kCols = kPinnedResidualCols;
  double x[kNqv];
  for (int i = 0; i < kNv; ++i) {
    x[i] = q[i];
    x[kNv + i] = qd[i];
  }
  auto f = [&](const auto* xs, auto* ys) {
    using S = std::decay_t<decltype(*xs)>;
    S qdds[kNv], us[kNj], ls[6];
    for (int i = 0; i < kNv; ++i) qdds[i] = S(qdd[i]);
    for (int j = 0; j < kNj; ++j) us[j] = S(u[j]);
    for (int i = 0; i < 6; ++i) ls[i] = S(lambda[i]);
    pinned_dynamics_residual(m, xs, xs + kNv, qdds, us, ls, stance, ys);
  };
  double jqv[kRows * kNqv];
  value_and_jacobian_eigen<kNqv, kRows>(f, x, r, jqv);  // measured faster than Dual<32>
  for (int row = 0; row < kRows; ++row) {
    for (int c = 0; c < kNqv; ++c) jac[row * kCols + c] = jqv[row * kNqv + c];
    for (int c = kNqv; c < kCols; ++c) jac[row * kCols + c] = 0.0;
  }
  const Eigen::Map<const VecN<double>> qv(q);
  MatN<double> D;
  mass_matrix(m, VecN<double>(qv), D);
  Mat6N<double> J;
  site_jacobian6(m, VecN<double>(qv), stance, J);
  constexpr int cqdd = kNqv, cu = 3 * kNv, cl = 3 * kNv + kNj;
  for (int i = 0; i < kNv; ++i) {
    for (int c = 0; c < kNv; ++c) jac[i * kCols + cqdd + c] = D(i, c);
    for (int c = 0; c < 6; ++c) jac[i * kCols + cl + c] = -J(c, i);
  }
  for (int i = 0; i < 6; ++i)
    for (int c = 0; c < kNv; ++c) jac[(kNv + i) * kCols + cqdd + c] = J(i, c);
  for (int j = 0; j < kNj; ++j) jac[(kLegOffset + j) * kCols + cu + j] = -m.gear[kLegOffset + j];
}

}  // namespace dyn
}  // namespace cosmos
