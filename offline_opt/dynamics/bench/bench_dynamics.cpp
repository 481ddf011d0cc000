// Times cosmos_dyn: M(q), h(q, q̇), one foot Jacobian, and the Jacobian of one per-node
// dynamics defect (eqs. 2 + 4, 64 local variables) with Dual<64> and with Eigen's
// AutoDiffScalar<Matrix<double, 64, 1>>. Prints p50/p90 ns per evaluation.
// Usage: cosmos_dyn_bench [MODEL.xml [SAMPLES]]   (default: models/cosmos_opt.xml, 200)
#include "cosmos/dyn/autodiff.hpp"
#include "cosmos/dyn/autodiff_eigen.hpp"
#include "cosmos/dyn/defect.hpp"
#include "cosmos/dyn/rbd.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace cosmos::dyn;

namespace {

// Per-node defect of the stance phase with the left foot pinned:
//   x = [q (16), q̇ (16), q̈ (16), u (10), λ (6)] -> y = [D q̈ + h - B u - J^T λ (16); J q̈ + J̇ q̇ (6)]
constexpr int kNx = 3 * kNv + kNj + 6;
constexpr int kNy = kPinnedResidualRows;

struct Defect {
  const RobotModel* m;
  template <class S>
  void operator()(const S* x, S* y) const {
    pinned_dynamics_residual(*m, x, x + kNv, x + 2 * kNv, x + 3 * kNv, x + 3 * kNv + kNj, kLSole, y);
  }
};

volatile double g_sink;

// Runs fn `reps` times per sample, `samples` samples; returns sorted ns per call.
template <class Fn>
std::vector<double> time_ns(Fn fn, int reps, int samples) {
  std::vector<double> t;
  for (int s = 0; s < samples; ++s) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) fn(r);
    const auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / reps);
  }
  std::sort(t.begin(), t.end());
  return t;
}

void report(const char* name, const std::vector<double>& t) {
  std::printf("%-48s min %9.0f  p50 %9.0f  p90 %9.0f ns\n", name, t.front(), t[t.size() / 2],
              t[t.size() * 9 / 10]);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : COSMOS_DYN_OPT_MODEL;
  RobotModel m;
  std::string err;
  if (!RobotModel::load(path, &m, &err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 1;
  }
  const int ns = argc > 2 ? std::atoi(argv[2]) : 200;
  if (ns < 1) {
    std::fprintf(stderr, "cosmos_dyn_bench: SAMPLES must be a positive integer\n");
    return 1;
  }
  // A pool of random states, cycled so nothing is constant-folded.
  constexpr int kPool = 64;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::array<double, kNx>> xs(kPool);
  for (auto& x : xs)
    for (double& v : x) v = u(rng);
  auto q_of = [&](int r) { return Eigen::Map<const VecN<double>>(xs[r % kPool].data()); };
  auto qd_of = [&](int r) { return Eigen::Map<const VecN<double>>(xs[r % kPool].data() + kNv); };

  std::printf("cosmos_dyn benchmark (%s), %d samples\n", path.c_str(), ns);
  MatN<double> M;
  report("mass_matrix (CRBA, double)", time_ns([&](int r) {
    mass_matrix(m, VecN<double>(q_of(r)), M); g_sink = M(3, 3); }, 1000, ns));
  VecN<double> h;
  report("bias_forces (RNEA, double)", time_ns([&](int r) {
    bias_forces(m, VecN<double>(q_of(r)), VecN<double>(qd_of(r)), h); g_sink = h[5]; }, 1000, ns));
  Mat3N<double> Jp, Jr;
  report("site_jacobian l_sole (double, incl. FK)", time_ns([&](int r) {
    site_jacobian(m, VecN<double>(q_of(r)), kLSole, Jp, Jr); g_sink = Jp(0, 8); }, 1000, ns));
  Defect d{&m};
  double y[kNy], jac[kNy * kNx];
  report("defect value (double)", time_ns([&](int r) {
    d(static_cast<const double*>(xs[r % kPool].data()), y); g_sink = y[3]; }, 1000, ns));
  report("defect 22x64 Jacobian, Dual<64>", time_ns([&](int r) {
    value_and_jacobian<kNx, kNy>(d, xs[r % kPool].data(), y, jac); g_sink = jac[77]; }, 20, ns));
  report("defect 22x64 Jacobian, 2 x Dual<32>", time_ns([&](int r) {
    value_and_jacobian<kNx, kNy, 32>(d, xs[r % kPool].data(), y, jac); g_sink = jac[77]; }, 20, ns));
  report("defect 22x64 Jacobian, Eigen AutoDiffScalar<64>", time_ns([&](int r) {
    value_and_jacobian_eigen<kNx, kNy>(d, xs[r % kPool].data(), y, jac); g_sink = jac[77]; }, 20, ns));
  return 0;
}
