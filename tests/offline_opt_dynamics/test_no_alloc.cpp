// The evaluation functions never touch the heap. Own executable: it turns on Eigen's
// runtime malloc check (with an assert that throws, also under NDEBUG) and counts every
// operator new in the process; those settings must not leak into other test files.
#include <cstdlib>
#include <new>
#include <stdexcept>

#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x) \
  do {                  \
    if (!(x)) throw std::runtime_error("Eigen assertion: " #x); \
  } while (0)

#include "cosmos/dyn/autodiff.hpp"
#include "cosmos/dyn/autodiff_eigen.hpp"
#include "cosmos/dyn/defect.hpp"
#include "cosmos/dyn/impact.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace {
std::atomic<long> g_news{0};
}
void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace cosmos {
namespace dyn {
namespace {

TEST(NoAllocationTest, EvaluationFunctionsNeverAllocate) {
  RobotModel m;
  std::string err;
  ASSERT_TRUE(RobotModel::load(COSMOS_DYN_OPT_MODEL, &m, &err)) << err;
  VecN<double> q, qd, qdd, tau, qp;
  q.setLinSpaced(-0.5, 0.7);
  qd.setLinSpaced(1.0, -1.0);
  qdd.setConstant(0.3);
  double x[kPinnedResidualCols], r[kPinnedResidualRows], jac[kPinnedResidualRows * kPinnedResidualCols];
  for (int i = 0; i < kPinnedResidualCols; ++i) x[i] = 0.01 * i;
  auto full = [&](const auto* xs, auto* ys) {
    pinned_dynamics_residual(m, xs, xs + kNv, xs + 2 * kNv, xs + 3 * kNv, xs + 3 * kNv + kNj, kLSole, ys);
  };

  const long before = g_news.load();
  Eigen::internal::set_is_malloc_allowed(false);
  MatN<double> M;
  mass_matrix(m, q, M);
  bias_forces(m, q, qd, tau);
  inverse_dynamics(m, q, qd, qdd, tau);
  Mat6N<double> J;
  site_jacobian6(m, q, kRSole, J);
  Vec3<double> a, b;
  site_jdot_qdot(m, q, qd, kRSole, a, b);
  Centroidal<double> c;
  centroidal(m, q, qd, c);
  volatile double e = kinetic_energy(m, q, qd) + potential_energy(m, q) + centroidal_kinetic_energy(c);
  (void)e;
  Eigen::Matrix<double, 6, 1> imp;
  EXPECT_TRUE(impact_map<6>(m, q, qd, J, qp, imp));
  value_and_jacobian<kPinnedResidualCols, kPinnedResidualRows>(full, x, r, jac);
  value_and_jacobian_eigen<kPinnedResidualCols, kPinnedResidualRows>(full, x, r, jac);
  pinned_dynamics_residual_jacobian(m, x, x + kNv, x + 2 * kNv, x + 3 * kNv, x + 3 * kNv + kNj, kLSole, r, jac);
  Eigen::Matrix<double, 6, 1> lambda;
  EXPECT_TRUE(forward_dynamics_pinned(m, q, qd, tau, kLSole, qdd, lambda));
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_news.load() - before, 0) << "operator new called during evaluation";
}

// The check above can fail: a std::vector in the measured region is caught.
TEST(NoAllocationTest, CounterSeesAnAllocation) {
  const long before = g_news.load();
  volatile int n = 10;
  std::vector<double> v(n);  // std::allocator calls operator new
  v[0] = 1.0;
  EXPECT_GE(g_news.load() - before, 1);
  Eigen::internal::set_is_malloc_allowed(false);
  EXPECT_THROW({ Eigen::MatrixXd big(50, 50); (void)big; }, std::runtime_error);
  Eigen::internal::set_is_malloc_allowed(true);
}

}  // namespace
}  // namespace dyn
}  // namespace cosmos
