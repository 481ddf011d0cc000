#include <gtest/gtest.h>
#include "cosmos/dyn/autodiff.hpp"
#include "cosmos/dyn/impact.hpp"
using namespace cosmos::dyn;
TEST(Compile, AllTemplatesInstantiate) {
  RobotModel m;
  std::string err;
  ASSERT_TRUE(RobotModel::load(COSMOS_DYN_OPT_MODEL, &m, &err)) << err;
  VecN<double> q = VecN<double>::Zero(), qd = q, tau;
  MatN<double> M;
  mass_matrix(m, q, M);
  inverse_dynamics(m, q, qd, qd, tau);
  using D = Dual<8>;
  VecN<D> qq = VecN<D>::Zero(), qqd = qq, tt;
  MatN<D> MM;
  mass_matrix(m, qq, MM);
  inverse_dynamics(m, qq, qqd, qqd, tt);
  Centroidal<D> c; centroidal(m, qq, qqd, c);
  Vec3<D> a, b; site_jdot_qdot(m, qq, qqd, kLSole, a, b);
  Mat6N<D> J; site_jacobian6(m, qq, kLSole, J);
  D e = kinetic_energy(m, qq, qqd) + potential_energy(m, qq) + centroidal_kinetic_energy(c);
  (void)e;
  Mat6N<double> Jd; site_jacobian6(m, q, kLSole, Jd);
  VecN<double> qp; Eigen::Matrix<double,6,1> imp;
  impact_map<6>(m, q, qd, Jd, qp, imp);
  double x[3] = {1, 2, 3}, y[2], jac[6];
  value_and_jacobian<3, 2>([](const auto* x, auto* y) { y[0] = x[0] * x[1]; y[1] = sin(x[2]); }, x, y, jac);
  EXPECT_DOUBLE_EQ(jac[0], 2.0);
}
