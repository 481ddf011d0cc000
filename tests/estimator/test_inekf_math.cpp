// The estimator's small matrix and Lie-group helpers against Eigen.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "rtc_inekf_math.h"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d to_eigen(const double A[3][3]) {
  Matrix3d M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = A[i][j];
  return M;
}

void gammas(const Vector3d &phi, Matrix3d *G0, Matrix3d *G1, Matrix3d *G2) {
  double p[3] = {phi[0], phi[1], phi[2]}, a[3][3], b[3][3], c[3][3];
  rtc_inekf_so3_gammas(p, a, b, c);
  *G0 = to_eigen(a);
  *G1 = to_eigen(b);
  *G2 = to_eigen(c);
}

Matrix3d exp_eigen(const Vector3d &phi) {
  const double t = phi.norm();
  if (t == 0) return Matrix3d::Identity();
  return Eigen::AngleAxisd(t, phi / t).toRotationMatrix();
}

}  // namespace

TEST(InekfMathTest, ExpMatchesAngleAxisOnBothSidesOfTheSeriesThreshold) {
  const double angles[] = {0.0, 1e-9, 1e-4, 0.0999999, 0.1000001, 0.5, 2.0, 3.1};
  const Vector3d axis = Vector3d(0.3, -0.5, 0.8).normalized();
  for (double t : angles) {
    Matrix3d G0, G1, G2;
    gammas(t * axis, &G0, &G1, &G2);
    EXPECT_LT((G0 - exp_eigen(t * axis)).cwiseAbs().maxCoeff(), 1e-14) << t;
    EXPECT_LT((G0 * G0.transpose() - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14) << t;
  }
}

// G1 = integral_0^1 Exp(s phi) ds and G2 = integral_0^1 (1 - s) Exp(s phi) ds:
// the exact velocity and position integrals of a constant body rate.
TEST(InekfMathTest, GammaFunctionsAreTheIntegralsOfExp) {
  const Vector3d phis[] = {Vector3d(0.01, -0.02, 0.03), Vector3d(0.4, 0.2, -0.9), Vector3d(0, 0, 2.5)};
  for (const Vector3d &phi : phis) {
    Matrix3d G0, G1, G2, I1 = Matrix3d::Zero(), I2 = Matrix3d::Zero();
    gammas(phi, &G0, &G1, &G2);
    const int n = 2000;  // Simpson's rule
    for (int k = 0; k <= n; ++k) {
      const double s = double(k) / n, w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      I1 += w * exp_eigen(s * phi);
      I2 += w * (1 - s) * exp_eigen(s * phi);
    }
    I1 /= 3.0 * n;
    I2 /= 3.0 * n;
    EXPECT_LT((G1 - I1).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((G2 - I2).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(InekfMathTest, NormalizeRestoresAnOrthonormalRotation) {
  Matrix3d R = exp_eigen(Vector3d(0.3, 0.2, -1.0));
  double A[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) A[i][j] = R(i, j) + 1e-6 * ((i * 3 + j) % 5 - 2);
  rtc_inekf_so3_normalize(A);
  const Matrix3d M = to_eigen(A);
  EXPECT_LT((M * M.transpose() - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(M.determinant(), 1.0, 1e-15);
  EXPECT_LT((M - R).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(InekfMathTest, CholeskySolveMatchesEigenAndRejectsIndefinite) {
  std::mt19937 rng(1);
  std::normal_distribution<double> N;
  Eigen::Matrix<double, 6, 6> A;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) A(i, j) = N(rng);
  const Eigen::Matrix<double, 6, 6> S = A * A.transpose() + 0.1 * Eigen::Matrix<double, 6, 6>::Identity();
  double L[6][6], b[6];
  for (int i = 0; i < 6; ++i) {
    b[i] = N(rng);
    for (int j = 0; j < 6; ++j) L[i][j] = S(i, j);
  }
  const Eigen::Matrix<double, 6, 1> want = Eigen::LLT<Eigen::Matrix<double, 6, 6>>(S).matrixL().solve(
      Eigen::Map<Eigen::Matrix<double, 6, 1>>(b));
  ASSERT_EQ(rtc_inekf_chol(&L[0][0], 6, 6), 0);
  rtc_inekf_chol_fwd(&L[0][0], 6, 6, b);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(b[i], want[i], 1e-12);
  double bad[2][2] = {{1, 2}, {2, 1}};
  EXPECT_EQ(rtc_inekf_chol(&bad[0][0], 2, 2), -1);
  double nan[1][1] = {{std::numeric_limits<double>::quiet_NaN()}};
  EXPECT_EQ(rtc_inekf_chol(&nan[0][0], 1, 1), -1);
}

TEST(InekfMathTest, AllFiniteSpotsNanAndInf) {
  double x[4] = {1, 2, 3, 4};
  EXPECT_EQ(rtc_inekf_all_finite(x, 4), 1);
  x[3] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rtc_inekf_all_finite(x, 4), 0);
  EXPECT_EQ(rtc_inekf_all_finite(x, 3), 1);
}
