// What the constraint and cost files of the gait formulation share: sizes, the ground
// frame, the Hessian pass lists of the robot's state, and flat-foot residuals. Internal
// to offline_opt/formulation (namespace cosmos::opt::terms).
#pragma once

#include <cosmos/dyn/model.hpp>
#include <cosmos/dyn/rbd.hpp>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace cosmos::opt::terms {

constexpr int kN = dyn::kNv;  // 16 coordinates
constexpr int kU = dyn::kNj;  // 10 torques
using V16 = Eigen::Matrix<double, kN, 1>;
using Vec3 = Eigen::Vector3d;

template <class S>
dyn::VecN<S> load16(const S* x) {
  dyn::VecN<S> v;
  for (int i = 0; i < kN; ++i) v(i) = x[i];
  return v;
}

template <class S>
S dot3(const Vec3& a, const dyn::Vec3<S>& b) {
  return a.x() * b.x() + a.y() * b.y() + a.z() * b.z();
}

inline dyn::SiteId sole(bool left) { return left ? dyn::kLSole : dyn::kRSole; }

// The ground frame: t along the slope (uphill +x), l lateral, n normal.
struct Ground {
  Vec3 t, l, n;
};

inline Ground ground_of(double slope_deg) {
  const double a = slope_deg * M_PI / 180.0;
  return {Vec3(std::cos(a), 0, std::sin(a)), Vec3(0, 1, 0), Vec3(-std::sin(a), 0, std::cos(a))};
}

// Hessian passes (blocks.hpp). Every function of the robot's state below is a torso part
// plus one part per leg (the legs meet only through the torso: no leg-leg second
// derivatives), and none is curved in the base position (the kinematics is affine in it).
// So one Dual2 pass per leg over the torso's orientation and that leg's joints is exact.
// q of a node starts at block input `off`.
constexpr int kLegFirst[2] = {dyn::kLHipRoll, dyn::kRHipRoll};  // [0] left, [1] right
inline std::array<int, 8> orient_and_leg(int off, bool left) {
  std::array<int, 8> a{};
  for (int i = 0; i < 3; ++i) a[i] = off + dyn::kBaseYaw + i;
  for (int j = 0; j < 5; ++j) a[3 + j] = off + kLegFirst[left ? 0 : 1] + j;
  return a;
}
// Both legs' passes for a q at `off`.
inline std::vector<std::array<int, 8>> per_leg(int off) {
  return {orient_and_leg(off, true), orient_and_leg(off, false)};
}
// Passes over (q, qd) of one node (q at off, qd at off + 16): the torso's orientation,
// the base velocities [first_base_qd, 6) and one leg's joints and joint rates.
template <int P>
std::array<int, P> state_pass(int off, bool left, int first_base_qd) {
  static_assert(P >= 16, "");
  std::array<int, P> a{};
  int k = 0;
  for (int i : orient_and_leg(off, left)) a[k++] = i;
  for (int i = first_base_qd; i < 6; ++i) a[k++] = off + kN + i;
  for (int j = 0; j < 5; ++j) a[k++] = off + kN + kLegFirst[left ? 0 : 1] + j;
  if (k != P) throw std::logic_error("state_pass: size mismatch");
  return a;
}

// Flat-foot orientation residuals of a sole rotation R relative to the ground:
// pitch (n . x), roll (n . y), yaw (l . x). Zero when the sole lies flat, facing +x.
template <class S>
void flat_residuals(const Ground& g, const dyn::Mat3<S>& R, S* r) {
  const dyn::Vec3<S> x = R.col(0), y = R.col(1);
  r[0] = dot3(g.n, x);
  r[1] = dot3(g.n, y);
  r[2] = dot3(g.l, x);
}

}  // namespace cosmos::opt::terms
