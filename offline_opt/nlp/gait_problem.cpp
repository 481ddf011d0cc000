#include "gait_problem.hpp"

#include <cosmos/dyn/rbd.hpp>

#include <algorithm>
#include <cmath>

#include "blocks.hpp"
#include "hs_defect.hpp"

#include <cosmos/dyn/hessian.hpp>

namespace cosmos::opt {
namespace {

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

dyn::SiteId sole(bool left) { return left ? dyn::kLSole : dyn::kRSole; }

// The ground frame: t along the slope (uphill +x), l lateral, n normal.
struct Ground {
  Vec3 t, l, n;
};

// Hessian passes (blocks.hpp). Every function of the robot's state below is a torso part
// plus one part per leg (the legs meet only through the torso: no leg-leg second
// derivatives), and none is curved in the base position (the kinematics is affine in it).
// So one Dual2 pass per leg over the torso's orientation and that leg's joints is exact.
// q of a node starts at block input `off`.
constexpr int kLegFirst[2] = {dyn::kLHipRoll, dyn::kRHipRoll};  // [0] left, [1] right
std::array<int, 8> orient_and_leg(int off, bool left) {
  std::array<int, 8> a{};
  for (int i = 0; i < 3; ++i) a[i] = off + dyn::kBaseYaw + i;
  for (int j = 0; j < 5; ++j) a[3 + j] = off + kLegFirst[left ? 0 : 1] + j;
  return a;
}
// Both legs' passes for a q at `off`.
std::vector<std::array<int, 8>> per_leg(int off) {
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

// ---- block functions (each returns a generic lambda; one type per factory) ----

// eq. (2) at one node: ID(q, qd, qdd) - B u - J^T lam. In: q, qd, qdd, u, lam (64).
auto dynamics_fn(const dyn::RobotModel* m, dyn::SiteId st) {
  return [m, st](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x), qd = load16(x + kN), qdd = load16(x + 2 * kN);
    dyn::VecN<S> tau;
    dyn::inverse_dynamics(*m, q, qd, qdd, tau);
    dyn::Mat6N<S> J;
    dyn::site_jacobian6(*m, q, st, J);
    const S* u = x + 3 * kN;
    const S* lam = u + kU;
    for (int i = 0; i < kN; ++i) {
      S r = tau(i);
      for (int c = 0; c < 6; ++c) r -= J(c, i) * lam[c];
      if (i >= dyn::kLegOffset) r -= m->gear[i] * u[i - dyn::kLegOffset];
      y[i] = r;
    }
  };
}

// Stance sole pinned at a fixed point p0 and flat. In: q (16). Out: 6.
auto pin_abs_fn(const dyn::RobotModel* m, dyn::SiteId st, Ground g, Vec3 p0) {
  return [m, st, g, p0](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x);
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, q, k);
    const dyn::Vec3<S> p = dyn::site_position_k(*m, k, st);
    for (int i = 0; i < 3; ++i) y[i] = p(i) - p0(i);
    flat_residuals(g, dyn::site_rotation_k(*m, k, st), y + 3);
  };
}

// Stance sole at node k where it was at node 0, and flat. In: q_k, q_0 (32). Out: 6.
auto pin_rel_fn(const dyn::RobotModel* m, dyn::SiteId st, Ground g) {
  return [m, st, g](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> qk = load16(x), q0 = load16(x + kN);
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, qk, k);
    const dyn::Vec3<S> p = dyn::site_position_k(*m, k, st);
    const dyn::Vec3<S> p0 = dyn::site_position(*m, q0, st);
    for (int i = 0; i < 3; ++i) y[i] = p(i) - p0(i);
    flat_residuals(g, dyn::site_rotation_k(*m, k, st), y + 3);
  };
}

// J(q) qd of a sole (6): eq. (3) at a node, also eq. (A2). In: q, qd (32).
auto sole_velocity_fn(const dyn::RobotModel* m, dyn::SiteId s) {
  return [m, s](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    dyn::Vec3<S> lin, ang;
    dyn::site_velocity(*m, load16(x), load16(x + kN), s, lin, ang);
    for (int i = 0; i < 3; ++i) y[i] = lin(i), y[3 + i] = ang(i);
  };
}

// Sole acceleration J(q) q̈ + J̇(q, q̇) q̇ (6: linear m/s^2; angular rad/s^2), eq. (4).
// In: q, qd, qdd (48).
auto sole_acceleration_fn(const dyn::RobotModel* m, dyn::SiteId s) {
  return [m, s](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x), qd = load16(x + kN), qdd = load16(x + 2 * kN);
    dyn::Mat6N<S> J;
    dyn::site_jacobian6(*m, q, s, J);
    dyn::Vec3<S> lin, ang;
    dyn::site_jdot_qdot(*m, q, qd, s, lin, ang);
    for (int c = 0; c < 6; ++c) {
      S r = c < 3 ? lin(c) : ang(c - 3);
      for (int i = 0; i < kN; ++i) r += J(c, i) * qdd(i);
      y[c] = r;
    }
  };
}

// Impact map (A1)-(A2): D(q)(qd+ - qd-) - J^T dF (16); J qd+ (6).
// In: q, qd-, qd+, dF (54). J: the landing sole.
auto impact_fn(const dyn::RobotModel* m, dyn::SiteId land) {
  return [m, land](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x), qm = load16(x + kN), qp = load16(x + 2 * kN);
    const S* f = x + 3 * kN;
    dyn::MatN<S> M;
    dyn::mass_matrix(*m, q, M);
    dyn::Mat6N<S> J;
    dyn::site_jacobian6(*m, q, land, J);
    const dyn::VecN<S> dv = qp - qm;
    for (int i = 0; i < kN; ++i) {
      S r = S(0.0);
      for (int j = 0; j < kN; ++j) r += M(i, j) * dv(j);
      for (int c = 0; c < 6; ++c) r -= J(c, i) * f[c];
      y[i] = r;
    }
    for (int c = 0; c < 6; ++c) {
      S r = S(0.0);
      for (int j = 0; j < kN; ++j) r += J(c, j) * qp(j);
      y[kN + c] = r;
    }
  };
}

// Touchdown of the swing sole, eq. (11) + on the ground and flat.
// In: q, qd (32). Out: height, 3 flat residuals, v_t, v_l, v_n (<= 0).
auto touchdown_fn(const dyn::RobotModel* m, dyn::SiteId sw, Ground g) {
  return [m, sw, g](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x), qd = load16(x + kN);
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, q, k);
    dyn::forward_velocity(*m, qd, k);
    y[0] = dot3(g.n, dyn::site_position_k(*m, k, sw));
    flat_residuals(g, dyn::site_rotation_k(*m, k, sw), y + 1);
    dyn::Vec3<S> lin, ang;
    dyn::site_velocity_k(*m, k, sw, lin, ang);
    y[4] = dot3(g.t, lin);
    y[5] = dot3(g.l, lin);
    y[6] = dot3(g.n, lin);
  };
}

// The first swing sole at the start of the motion (a normal walk's start): on the ground
// and flat (4), its offset from the stance sole along the slope plus v ts (0 when it is
// one step length behind), and its lateral distance from the stance sole.
// In: q, ts (17). Out: 6.
auto start_fn(const dyn::RobotModel* m, dyn::SiteId st, dyn::SiteId sw, Ground g, double v) {
  const double side = (sw == dyn::kLSole) ? 1.0 : -1.0;
  return [m, st, sw, g, v, side](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, load16(x), k);
    const dyn::Vec3<S> psw = dyn::site_position_k(*m, k, sw);
    const dyn::Vec3<S> d = psw - dyn::site_position_k(*m, k, st);
    y[0] = dot3(g.n, psw);
    flat_residuals(g, dyn::site_rotation_k(*m, k, sw), y + 1);
    y[4] = dot3(g.t, d) + v * x[kN];
    y[5] = side * d(1);
  };
}

// Where the swing sole lands (end of a step): its offset from the stance sole along the
// slope minus v ts (0 when it lands one step length ahead). In: q_end, ts (17). Out: 1.
auto placement_fn(const dyn::RobotModel* m, dyn::SiteId st, dyn::SiteId sw, Ground g, double v) {
  return [m, st, sw, g, v](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, load16(x), k);
    y[0] = dot3(g.t, dyn::Vec3<S>(dyn::site_position_k(*m, k, sw) - dyn::site_position_k(*m, k, st))) -
           v * x[kN];
  };
}

// Swing path at a node: sole height above ground (eq. 6 at mid step), toe-up pitch
// sine (eq. 8), lateral distance from the stance sole; torso minus stance sole (eq. 7).
// In: q (16). Out: 6.
auto path_fn(const dyn::RobotModel* m, dyn::SiteId st, dyn::SiteId sw, Ground g) {
  const double side = (sw == dyn::kLSole) ? 1.0 : -1.0;
  return [m, st, sw, g, side](const auto* x, auto* y) {
    using S = std::decay_t<decltype(*x)>;
    const dyn::VecN<S> q = load16(x);
    dyn::Kinematics<S> k;
    dyn::forward_kinematics(*m, q, k);
    const dyn::Vec3<S> psw = dyn::site_position_k(*m, k, sw);
    const dyn::Vec3<S> pst = dyn::site_position_k(*m, k, st);
    y[0] = dot3(g.n, psw);
    y[1] = dot3(g.n, dyn::Vec3<S>(dyn::site_rotation_k(*m, k, sw).col(0)));
    y[2] = side * (psw(1) - pst(1));
    for (int i = 0; i < 3; ++i) y[3 + i] = q(dyn::kBaseX + i) - pst(i);
  };
}

// eq. (19): KE(end, after impact) - KE(start) (J). In: q0, qd0, qN, qd+ (64).
auto criterion_fn(const dyn::RobotModel* m) {
  return [m](const auto* x, auto* y) {
    y[0] = dyn::kinetic_energy(*m, load16(x + 2 * kN), load16(x + 3 * kN)) -
           dyn::kinetic_energy(*m, load16(x), load16(x + kN));
  };
}

// Total energy for the objective: KE + m |g| (height of the CoG above the slope plane).
auto energy_fn(const dyn::RobotModel* m, Ground g) {
  const double mg = m->total_mass * m->gravity.norm();
  return [m, g, mg](const auto* x, auto* y) {
    const auto q = load16(x);
    const auto qd = load16(x + kN);
    y[0] = dyn::kinetic_energy(*m, q, qd) + mg * dot3(g.n, dyn::com_position(*m, q));
  };
}

// Horizontal CoG velocity, m/s. In: q, qd (32).
auto com_vx_fn(const dyn::RobotModel* m) {
  return [m](const auto* x, auto* y) {
    y[0] = dyn::com_velocity(*m, load16(x), load16(x + kN))(0);
  };
}

// The dynamics blocks with a cheaper exact Jacobian: eq. (2) is linear in qdd, u and
// lam (columns: D(q), -B, -J^T), so dual numbers are needed only along q and qd.
// (Also affine in the tail [32, 64) for the generic Hessian; the override is faster.)
template <class F>
class DynamicsSet : public BlockSet<64, 16, F, 32, 32> {
 public:
  DynamicsSet(std::string name, const dyn::RobotModel* m, dyn::SiteId st)
      : BlockSet<64, 16, F, 32, 32>(std::move(name)), m_(m), st_(st),
        plan_({state_pass<16>(0, true, 3), state_pass<16>(0, false, 3)}) {}
  void jacobian(const double* x, double* vals) const override {
    double in[64], out[16], Jqv[16 * 32];
    for (const auto& b : this->blocks_) {
      for (int i = 0; i < 64; ++i) in[i] = x[b.cols[i]];
      const auto partial = over_q_qd(b, in);
      dyn::value_and_jacobian<32, 16>(partial, in, out, Jqv);
      const dyn::VecN<double> q = load16(static_cast<const double*>(in));
      dyn::MatN<double> M;
      dyn::mass_matrix(*m_, q, M);
      dyn::Mat6N<double> J;
      dyn::site_jacobian6(*m_, q, st_, J);
      for (int r = 0; r < 16; ++r) {
        double* row = vals + 64 * r;
        for (int c = 0; c < 32; ++c) row[c] = Jqv[32 * r + c];
        for (int c = 0; c < 16; ++c) row[32 + c] = M(r, c);
        for (int j = 0; j < kU; ++j)
          row[48 + j] = (r == dyn::kLegOffset + j) ? -m_->gear[r] : 0.0;
        for (int c = 0; c < 6; ++c) row[58 + c] = -J(c, r);
      }
      vals += 64 * 16;
    }
  }
  // Second derivatives over (q, qd): one Dual2<16> pass per leg (state_pass): the base
  // position and, by Galilean invariance, the base's linear velocity do not enter
  // eq. (2) at all, and the legs meet only through the torso. q̈ and λ meet q only
  // through D(q) q̈ and J(q)^T λ: mixed terms d/dq (D λ_dyn) and d/dq (J λ_dyn); u is
  // linear.
  bool hessian_structure(std::vector<Nz>* nz) const override {
    for (const auto& b : this->blocks_) {
      for (const auto& [i, j] : plan_.pairs()) nz->push_back({b.cols[i], b.cols[j]});
      for (int c : kMixedCols())
        for (int i = 0; i < kN; ++i) nz->push_back({b.cols[c], b.cols[i]});
    }
    return true;
  }
  void hessian(const double* x, const double* lambda, double* vals) const override {
    double in[64];
    const int per_block = static_cast<int>(plan_.pairs().size()) + 22 * kN;
    for (const auto& b : this->blocks_) {
      if (std::all_of(lambda, lambda + 16, [](double v) { return v == 0; })) {
        vals = std::fill_n(vals, per_block, 0.0);  // no weight: skip
        lambda += 16;
        continue;
      }
      for (int i = 0; i < 64; ++i) in[i] = x[b.cols[i]];
      vals = plan_.template values<64, 16>(b.f, in, lambda, vals);
      using D = dyn::Dual<kN>;
      dyn::VecN<D> q;
      for (int i = 0; i < kN; ++i) q(i) = D::variable(in[i], i);
      dyn::MatN<D> M;
      dyn::mass_matrix(*m_, q, M);
      dyn::Mat6N<D> J;
      dyn::site_jacobian6(*m_, q, st_, J);
      for (int c = 0; c < kN; ++c, vals += kN)  // d/dq_i sum_r lam_r D_rc
        for (int i = 0; i < kN; ++i) {
          double s = 0;
          for (int r = 0; r < kN; ++r) s += lambda[r] * M(r, c).d[i];
          vals[i] = s;
        }
      for (int c = 0; c < 6; ++c, vals += kN)  // d/dq_i of -sum_r lam_r J_cr
        for (int i = 0; i < kN; ++i) {
          double s = 0;
          for (int r = 0; r < kN; ++r) s -= lambda[r] * J(c, r).d[i];
          vals[i] = s;
        }
      lambda += 16;
    }
  }

 private:
  // The block's function of (q, qd) alone, q̈, u, λ held at in[32..64).
  template <class B>
  static auto over_q_qd(const B& b, const double* in) {
    return [&b, in](const auto* xs, auto* y) {
      using S = std::decay_t<decltype(*xs)>;
      S full[64];
      for (int i = 0; i < 32; ++i) full[i] = xs[i];
      for (int i = 32; i < 64; ++i) full[i] = S(in[i]);
      b.f(static_cast<const S*>(full), y);
    };
  }
  static std::array<int, 22> kMixedCols() {  // q̈ (32..47) then λ (58..63)
    std::array<int, 22> c{};
    for (int i = 0; i < 16; ++i) c[i] = 32 + i;
    for (int i = 0; i < 6; ++i) c[16 + i] = 58 + i;
    return c;
  }
  const dyn::RobotModel* m_;
  dyn::SiteId st_;
  HessianPlan<16> plan_;
};

// ---- LGL collocation defects: sum_i D_ki y_i - (ts/2) dy_k = 0, 16 rows per node ----
class LglDefectSet : public ConstraintSet {
 public:
  LglDefectSet(std::string name, const Eigen::MatrixXd& D, int ts, int y, int dy, double scale)
      : ConstraintSet(std::move(name), static_cast<int>(D.rows()) * kN),
        D_(D), ts_(ts), y_(y), dy_(dy), scale_(scale) {}
  void eval(const double* x, double* g) const override {
    const int n = static_cast<int>(D_.rows());
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < kN; ++j) {
        double s = 0;
        for (int i = 0; i < n; ++i) s += D_(k, i) * x[y_ + kN * i + j];
        *g++ = s - 0.5 * x[ts_] * x[dy_ + kN * k + j];
      }
  }
  void structure(std::vector<Nz>* nz) const override {
    const int n = static_cast<int>(D_.rows());
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < kN; ++j) {
        const int r = kN * k + j;
        for (int i = 0; i < n; ++i) nz->push_back({r, y_ + kN * i + j});
        nz->push_back({r, dy_ + kN * k + j});
        nz->push_back({r, ts_});
      }
  }
  void jacobian(const double* x, double* v) const override {
    const int n = static_cast<int>(D_.rows());
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < kN; ++j) {
        for (int i = 0; i < n; ++i) *v++ = D_(k, i);
        *v++ = -0.5 * x[ts_];
        *v++ = -0.5 * x[dy_ + kN * k + j];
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

// ---- second derivatives of one node's scalar phi(q, qd), packed lower over [q, qd] ----
// Generic: one Dual2<32> pass.
template <class F>
struct DenseNodeHessian {
  F f;
  void operator()(const double* in, double* he) const {
    const double one = 1.0;
    double e;
    dyn::value_and_weighted_hessian<2 * kN, 1>(f, in, &one, &e, he);
  }
};
// The total energy KE + V(q) (energy_fn) without a Dual2<32> pass: KE = ½ q̇ᵀ D(q) q̇, so
// d²/dq̇² = D(q) and d²/dq̇ dq = d(D(q) q̇)/dq (first-order duals over q); only d²/dq²
// needs second order, and there the per-leg passes apply (V is affine in the base
// position too). The whole objective Hessian: 33.2 -> 9.8 ms with it (bench_hessian).
template <class F>
struct EnergyNodeHessian {
  F f;
  const dyn::RobotModel* m;
  HessianPlan<8> plan = HessianPlan<8>(per_leg(0));
  void operator()(const double* in, double* he) const {
    constexpr int kH = 2 * kN * (2 * kN + 1) / 2;
    auto at = [](int i, int j) { return i * (i + 1) / 2 + j; };  // i >= j
    std::fill_n(he, kH, 0.0);
    double v[2 * 36];  // two passes of 8 inputs: at most 2 x 36 pairs
    const double one = 1.0;
    plan.template values<2 * kN, 1>(f, in, &one, v);
    for (size_t e = 0; e < plan.pairs().size(); ++e)
      he[at(plan.pairs()[e].first, plan.pairs()[e].second)] = v[e];
    using D = dyn::Dual<kN>;
    dyn::VecN<D> q;
    for (int i = 0; i < kN; ++i) q(i) = D::variable(in[i], i);
    dyn::MatN<D> M;
    dyn::mass_matrix(*m, q, M);
    const double* qd = in + kN;
    for (int r = 0; r < kN; ++r) {
      for (int j = 0; j < kN; ++j) {
        double s = 0;
        for (int c = 0; c < kN; ++c) s += M(r, c).d[j] * qd[c];
        he[at(kN + r, j)] = s;
      }
      for (int c = 0; c <= r; ++c) he[at(kN + r, kN + c)] = M(r, c).v;
    }
  }
};

// ---- costs over all nodes: sum_s (ts_s/2) sum_k w_k phi(x_sk)  ----
// phi = weight (e_sk - E)^2 for the energy objective, with E the variable "energy_ref"
// that the set energy_reference holds equal to e at the first node (the objective's
// reference, eq. 20); phi = weight (e_sk - target)^2 for the speed MSE (no reference).
// E as a variable keeps every node's Hessian block coupled to one scalar instead of to
// the first node's 32 states (docs/benchmarks.md "offline_opt: speed").
template <class F, class H = DenseNodeHessian<F>>
class NodeQuadratureCost : public CostTerm {
 public:
  // ref_col: column of E, or -1 for the fixed target.
  NodeQuadratureCost(std::string name, F f, H h, const GaitProblem* gp, double weight,
                     int ref_col, double target)
      : CostTerm(std::move(name)), f_(f), h_(std::move(h)), gp_(gp), w_(weight), ref_(ref_col),
        target_(target) {}

  double value(const double* x) const override {
    const double ref = reference(x);
    double sum = 0, e;
    for (int s = 0; s < gp_->steps(); ++s)
      for (int k = 0; k < gp_->nodes(); ++k) {
        node(x, s, k, &e, nullptr);
        sum += 0.5 * x[gp_->step(s).ts] * gp_->transcription().w(k) * (e - ref) * (e - ref);
      }
    return w_ * sum;
  }
  void add_gradient(const double* x, double* grad) const override {
    const double ref = reference(x);
    double e, J[2 * kN];
    for (int s = 0; s < gp_->steps(); ++s) {
      const StepIndex& si = gp_->step(s);
      for (int k = 0; k < gp_->nodes(); ++k) {
        node(x, s, k, &e, J);
        const double c = 0.5 * x[si.ts] * gp_->transcription().w(k), d = e - ref;
        grad[si.ts] += w_ * 0.5 * gp_->transcription().w(k) * d * d;
        for (int i = 0; i < kN; ++i) {
          grad[si.q + kN * k + i] += w_ * 2 * c * d * J[i];
          grad[si.qd + kN * k + i] += w_ * 2 * c * d * J[kN + i];
        }
        if (ref_ >= 0) grad[ref_] -= w_ * 2 * c * d;
      }
    }
  }
  // Per node (x = its q, qd; c = w ts w_k / 2, d = e - E): d2/dx2 c d^2 = 2c (g gᵀ + d He),
  // d2/dx dE = -2c g, d2/dE2 = 2c; with ts: w w_k d g and -w w_k d.
  bool hessian_structure(std::vector<Nz>* nz) const override {
    for (int s = 0; s < gp_->steps(); ++s)
      for (int k = 0; k < gp_->nodes(); ++k) {
        const auto a = node_cols(s, k);
        const int ts = gp_->step(s).ts;
        for (int i = 0; i < 2 * kN; ++i) {
          for (int j = 0; j <= i; ++j) nz->push_back({a[i], a[j]});
          nz->push_back({a[i], ts});
          if (ref_ >= 0) nz->push_back({a[i], ref_});
        }
        if (ref_ >= 0) nz->push_back({ts, ref_});
      }
    if (ref_ >= 0) nz->push_back({ref_, ref_});
    return true;
  }
  void hessian(const double* x, double factor, double* v) const override {
    constexpr int kH = 2 * kN * (2 * kN + 1) / 2;
    const double ref = reference(x);
    double in[2 * kN], e, he[kH], ge[2 * kN], ee = 0;
    for (int s = 0; s < gp_->steps(); ++s)
      for (int k = 0; k < gp_->nodes(); ++k) {
        node_in(x, s, k, in);
        h_(in, he);
        dyn::value_and_jacobian<2 * kN, 1>(f_, in, &e, ge);
        const double wk = gp_->transcription().w(k), c = factor * w_ * 0.5 * x[gp_->step(s).ts] * wk;
        const double d = e - ref, cts = factor * w_ * wk * d;
        for (int i = 0, t = 0; i < 2 * kN; ++i) {
          for (int j = 0; j <= i; ++j, ++t) *v++ = 2 * c * (ge[i] * ge[j] + d * he[t]);
          *v++ = cts * ge[i];
          if (ref_ >= 0) *v++ = -2 * c * ge[i];
        }
        if (ref_ >= 0) *v++ = -cts;
        ee += 2 * c;
      }
    if (ref_ >= 0) *v++ = ee;
  }

 private:
  double reference(const double* x) const { return ref_ >= 0 ? x[ref_] : target_; }
  std::array<int, 2 * kN> node_cols(int s, int k) const {
    std::array<int, 2 * kN> a;
    for (int i = 0; i < kN; ++i) a[i] = gp_->step(s).q + kN * k + i, a[kN + i] = gp_->step(s).qd + kN * k + i;
    return a;
  }
  void node_in(const double* x, int s, int k, double* in) const {
    const auto a = node_cols(s, k);
    for (int i = 0; i < 2 * kN; ++i) in[i] = x[a[i]];
  }
  void node(const double* x, int s, int k, double* e, double* J) const {
    double in[2 * kN];
    node_in(x, s, k, in);
    if (J)
      dyn::value_and_jacobian<2 * kN, 1>(f_, in, e, J);
    else
      f_(static_cast<const double*>(in), e);
  }
  F f_;
  H h_;
  const GaitProblem* gp_;
  double w_;
  int ref_;
  double target_;
};

// Small torque regulariser: weight sum_s sum_k w_k |u_sk|^2 (README: deviation).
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

Ground ground_of(double slope_deg) {
  const double a = slope_deg * M_PI / 180.0;
  return {Vec3(std::cos(a), 0, std::sin(a)), Vec3(0, 1, 0), Vec3(-std::sin(a), 0, std::cos(a))};
}

}  // namespace

GaitProblem::GaitProblem(const dyn::RobotModel& m, const RobotExtras& ex, const GaitSpec& g)
    : m_(m), ex_(ex), g_(g), tr_(make_transcription(g.f.transcription, g.f.nodes_per_step)), N_(g.f.nodes_per_step) {
  add_variables();
  add_transcription();
  add_contact();
  add_impacts();
  add_task_constraints();
  add_costs();
  initial_guess();
  p_.finalize();
}

bool stance_at_acceleration_level(const FormulationOptions& f) {
  if (f.stance_constraint == "auto") return f.transcription == "hermite-simpson";
  return f.stance_constraint == "acceleration";
}

Eigen::Vector3d GaitProblem::ground_normal() const { return ground_of(g_.slope_deg).n; }

double GaitProblem::energy(const V16& q, const V16& qd) const {
  double in[2 * kN], e;
  for (int i = 0; i < kN; ++i) in[i] = q(i), in[kN + i] = qd(i);
  energy_fn(&m_, ground_of(g_.slope_deg))(static_cast<const double*>(in), &e);
  return e;
}

void GaitProblem::add_variables() {
  const FormulationOptions& f = g_.f;
  using Eigen::VectorXd;
  auto rep = [&](const VectorXd& v) {
    VectorXd r(v.size() * N_);
    for (int k = 0; k < N_; ++k) r.segment(k * v.size(), v.size()) = v;
    return r;
  };
  VectorXd qlo(kN), qhi(kN), vlo(kN), vhi(kN), ulo(kU), uhi(kU), llo(6), lhi(6);
  for (int i = 0; i < kN; ++i) {
    qlo(i) = std::isfinite(m_.q_lower[i]) ? m_.q_lower[i] : -kInf;
    qhi(i) = std::isfinite(m_.q_upper[i]) ? m_.q_upper[i] : kInf;
    const double vmax = i < 3 ? 5.0 : ex_.qvel_max;  // base linear speed: 5 m/s (loose)
    vlo(i) = -vmax;
    vhi(i) = vmax;
  }
  qlo(dyn::kBaseZ) = -1.0;  // loose: eq. (7) bounds the torso relative to the stance sole
  qhi(dyn::kBaseZ) = 2.0;
  qlo(dyn::kBasePitch) = -f.torso_pitch_max;  // eq. (9)
  qhi(dyn::kBasePitch) = f.torso_pitch_max;
  for (int i : {int(dyn::kBaseYaw), int(dyn::kBaseRoll)}) {
    qlo(i) = -f.torso_roll_yaw_max;
    qhi(i) = f.torso_roll_yaw_max;
  }
  for (int j = 0; j < kU; ++j) {
    ulo(j) = std::max(m_.tau_lower[dyn::kLegOffset + j], -ex_.torque_max);
    uhi(j) = std::min(m_.tau_upper[dyn::kLegOffset + j], ex_.torque_max);
  }
  for (int c = 0; c < 3; ++c) llo(c) = -f.stance_force_max, lhi(c) = f.stance_force_max;
  for (int c = 3; c < 6; ++c) llo(c) = -f.stance_force_max, lhi(c) = f.stance_force_max;
  VectorXd ilo = VectorXd::Constant(6, -f.impact_force_max), ihi = -ilo;
  ilo(2) = 0.0;  // Table I: F_imp,z in (0, 300)
  VectorXd qs = VectorXd::Constant(kN, 1.0), vs = VectorXd::Constant(kN, 2.0);
  VectorXd as = VectorXd::Constant(kN, 20.0), us = VectorXd::Constant(kU, 30.0);
  VectorXd ls(6), is = VectorXd::Constant(6, 5.0);
  ls << 100, 100, 300, 20, 20, 5;
  const double ts0 = std::clamp(0.4, f.step_time_min, f.step_time_max);
  for (int s = 0; s < f.steps; ++s) {
    StepIndex si;
    si.left_stance = (s % 2 == 0);
    const std::string p = "step" + std::to_string(s) + "/";
    si.ts = p_.add_variables(p + "ts", VectorXd::Constant(1, f.step_time_min),
                             VectorXd::Constant(1, f.step_time_max), VectorXd::Constant(1, ts0),
                             VectorXd::Constant(1, 0.4));
    si.q = p_.add_variables(p + "q", rep(qlo), rep(qhi), VectorXd::Zero(N_ * kN), rep(qs));
    si.qd = p_.add_variables(p + "qd", rep(vlo), rep(vhi), VectorXd::Zero(N_ * kN), rep(vs));
    si.qdd = p_.add_variables(p + "qdd", VectorXd::Constant(N_ * kN, -kInf),
                              VectorXd::Constant(N_ * kN, kInf), VectorXd::Zero(N_ * kN), rep(as));
    si.u = p_.add_variables(p + "u", rep(ulo), rep(uhi), VectorXd::Zero(N_ * kU), rep(us));
    si.lam = p_.add_variables(p + "lambda", rep(llo), rep(lhi), VectorXd::Zero(N_ * 6), rep(ls));
    si.imp = p_.add_variables(p + "impulse", ilo, ihi, VectorXd::Zero(6), is);
    st_.push_back(si);
  }
  for (int s = 0; s + 1 < f.steps; ++s) st_[s].qd_plus = st_[s + 1].qd;
  st_.back().qd_plus = p_.add_variables("final/qd_plus", vlo, vhi, VectorXd::Zero(kN), vs);
}

// Collocation defects y -> dy of one step (same row scale for either scheme).
void GaitProblem::add_defects(const std::string& name, int ts, int y, int dy, double scale) {
  if (tr_.kind == TranscriptionKind::kLgl)
    p_.add_constraint(std::make_unique<LglDefectSet>(name, tr_.D, ts, y, dy, scale));
  else
    p_.add_constraint(
        std::make_unique<HsDefectSet>(name, N_, tr_.interval_dtau(), ts, y, dy, scale));
}

void GaitProblem::add_transcription() {
  for (int s = 0; s < steps(); ++s) {
    const StepIndex& si = st_[s];
    const std::string p = "/step" + std::to_string(s);
    add_defects(names::kDefectPos + p, si.ts, si.q, si.qd, 0.5);
    add_defects(names::kDefectVel + p, si.ts, si.qd, si.qdd, 2.0);
    using DynF = decltype(dynamics_fn(&m_, dyn::kLSole));
    auto dset = std::make_unique<DynamicsSet<DynF>>(names::kDynamics + p, &m_,
                                                    sole(si.left_stance));
    for (int k = 0; k < N_; ++k)
      dset->add_eq(cols_of<64>({{si.q + kN * k, kN}, {si.qd + kN * k, kN},
                                {si.qdd + kN * k, kN}, {si.u + kU * k, kU},
                                {si.lam + 6 * k, 6}}),
                   dynamics_fn(&m_, sole(si.left_stance)), 20.0);
    p_.add_constraint(std::move(dset));
  }
}

void GaitProblem::add_contact() {
  const Ground g = ground_of(g_.slope_deg);
  const FormulationOptions& f = g_.f;
  for (int s = 0; s < steps(); ++s) {
    const StepIndex& si = st_[s];
    const dyn::SiteId st = sole(si.left_stance);
    const std::string p = "/step" + std::to_string(s);
    const bool acc_level = stance_at_acceleration_level(f);
    if (s == 0) {
      auto pin = make_block_set<16, 6, 8>(names::kStancePin + p, pin_abs_fn(&m_, st, g, Vec3::Zero()));
      pin->set_passes({orient_and_leg(0, si.left_stance)});
      for (int k = 0; k < (acc_level ? 1 : N_); ++k)
        pin->add_eq(cols_of<16>({{si.q + kN * k, kN}}), pin_abs_fn(&m_, st, g, Vec3::Zero()), 0.05);
      p_.add_constraint(std::move(pin));
      auto v0 = make_block_set<32, 6, 8, 16>(names::kStanceVel0, sole_velocity_fn(&m_, st));
      v0->set_passes({orient_and_leg(0, si.left_stance)});
      v0->add_eq(cols_of<32>({{si.q, kN}, {si.qd, kN}}), sole_velocity_fn(&m_, st), 0.1);
      p_.add_constraint(std::move(v0));
    } else if (!acc_level) {
      auto pin = make_block_set<32, 6, 8>(names::kStancePin + p, pin_rel_fn(&m_, st, g));
      pin->set_passes({orient_and_leg(0, si.left_stance), orient_and_leg(kN, si.left_stance)});
      for (int k = 1; k < N_; ++k)
        pin->add_eq(cols_of<32>({{si.q + kN * k, kN}, {si.q, kN}}), pin_rel_fn(&m_, st, g), 0.05);
      p_.add_constraint(std::move(pin));
    }
    if (acc_level) {
      // Index-reduced stance (README "Transcription"): HS's defects leave alternating
      // q̇, q̈ modes that position rows at the nodes do not see.
      auto acc = make_block_set<48, 6, 16, 32>(names::kStanceAcc + p, sole_acceleration_fn(&m_, st));
      acc->set_passes({state_pass<16>(0, si.left_stance, 3)});  // Galilean: no base velocity
      for (int k = 0; k < N_; ++k)
        acc->add_eq(cols_of<48>({{si.q + kN * k, kN}, {si.qd + kN * k, kN}, {si.qdd + kN * k, kN}}),
                    sole_acceleration_fn(&m_, st), 1.0);
      p_.add_constraint(std::move(acc));
    }
    // Unilateral, friction-bounded stance wrench (inscribed pyramid) and, by default,
    // the centre of pressure inside the sole box (README: deviation from the paper).
    auto w = std::make_unique<LinearSet>(names::kWrench + p);
    const double mu = f.friction_mu / std::sqrt(2.0);
    for (int k = 0; k < N_; ++k) {
      const int c = si.lam + 6 * k;
      auto row = [&](const Vec3& fa, const Vec3& ma) {
        std::vector<std::pair<int, double>> t;
        for (int i = 0; i < 3; ++i) t.push_back({c + i, fa(i)}), t.push_back({c + 3 + i, ma(i)});
        w->add_row(t, 0.0, kInf, 100.0);
      };
      row(g.n, Vec3::Zero());
      for (double sg : {1.0, -1.0}) {
        row(mu * g.n + sg * g.t, Vec3::Zero());
        row(mu * g.n + sg * g.l, Vec3::Zero());
        if (f.cop_in_sole) {
          row(ex_.sole_half_length * g.n, sg * g.l);  // |m_l| <= hl f_n
          row(ex_.sole_half_width * g.n, sg * g.t);   // |m_t| <= hw f_n
        }
      }
    }
    p_.add_constraint(std::move(w));
  }
}

void GaitProblem::add_impacts() {
  const Ground g = ground_of(g_.slope_deg);
  const double mu = g_.f.friction_mu / std::sqrt(2.0);
  for (int s = 0; s < steps(); ++s) {
    const StepIndex& si = st_[s];
    const dyn::SiteId land = sole(!si.left_stance);
    const std::string p = "/step" + std::to_string(s);
    const int qe = si.q + kN * (N_ - 1), qde = si.qd + kN * (N_ - 1);
    auto imp = make_block_set<54, 22, 8, 16>(names::kImpact + p, impact_fn(&m_, land));
    imp->set_passes(per_leg(0));
    imp->add_eq(cols_of<54>({{qe, kN}, {qde, kN}, {si.qd_plus, kN}, {si.imp, 6}}),
                impact_fn(&m_, land), 1.0);
    p_.add_constraint(std::move(imp));
    // eq. (12) on the impulse (inscribed pyramid), with its CoP in the sole too.
    auto cone = std::make_unique<LinearSet>(names::kImpactCone + p);
    auto row = [&](const Vec3& fa, const Vec3& ma) {
      std::vector<std::pair<int, double>> t;
      for (int i = 0; i < 3; ++i) t.push_back({si.imp + i, fa(i)}), t.push_back({si.imp + 3 + i, ma(i)});
      cone->add_row(t, 0.0, kInf, 5.0);
    };
    for (double sg : {1.0, -1.0}) {
      row(mu * g.n + sg * g.t, Vec3::Zero());
      row(mu * g.n + sg * g.l, Vec3::Zero());
      if (g_.f.cop_in_sole) {
        row(ex_.sole_half_length * g.n, sg * g.l);
        row(ex_.sole_half_width * g.n, sg * g.t);
      }
    }
    p_.add_constraint(std::move(cone));
    auto td = make_block_set<32, 7, 8, 16>(names::kTouchdown + p, touchdown_fn(&m_, land, g));
    td->set_passes({orient_and_leg(0, !si.left_stance)});
    std::array<double, 7> lb{}, ub{}, sc;
    sc.fill(0.1);
    lb[6] = -kInf;  // v_n <= 0
    td->add(cols_of<32>({{qe, kN}, {qde, kN}}), touchdown_fn(&m_, land, g), lb, ub, sc);
    p_.add_constraint(std::move(td));
    if (s + 1 < steps()) {
      auto cont = std::make_unique<LinearSet>(names::kContinuity + p);
      for (int j = 0; j < kN; ++j)
        cont->add_row({{st_[s + 1].q + j, 1.0}, {qe + j, -1.0}}, 0.0, 0.0, 0.1);
      p_.add_constraint(std::move(cont));
    }
  }
}

void GaitProblem::add_task_constraints() {
  const Ground g = ground_of(g_.slope_deg);
  const FormulationOptions& f = g_.f;
  {
    // Without this the first swing sole may start anywhere on the ground, and at slow
    // speeds the solver starts (and keeps) the feet staggered 0.4 m apart (README).
    const StepIndex& s0 = st_[0];
    const dyn::SiteId st = sole(s0.left_stance), sw = sole(!s0.left_stance);
    dyn::Kinematics<double> k0;
    dyn::forward_kinematics(m_, V16::Zero().eval(), k0);
    const double spacing = 2 * std::abs(k0.p[dyn::kLHipRoll].y());  // hip centres' width
    const double tol = f.start_stance_tol_m;
    auto fn = start_fn(&m_, st, sw, g, g_.speed_mps);
    auto start = make_block_set<17, 6, 8>(names::kStart, fn);
    start->set_passes(per_leg(0));
    start->add(cols_of<17>({{s0.q, kN}, {s0.ts, 1}}), fn, {0, 0, 0, 0, -tol, spacing - tol},
               {0, 0, 0, 0, tol, spacing + tol}, {0.05, 0.05, 0.05, 0.05, 0.05, 0.05});
    p_.add_constraint(std::move(start));
  }
  auto speed = std::make_unique<LinearSet>(names::kSpeed);
  for (int s = 0; s < steps(); ++s) {
    const StepIndex& si = st_[s];
    const dyn::SiteId st = sole(si.left_stance), sw = sole(!si.left_stance);
    auto path = make_block_set<16, 6, 8>(names::kPath + std::string("/step") + std::to_string(s),
                                         path_fn(&m_, st, sw, g));
    path->set_passes(per_leg(0));
    for (int k = 0; k < N_; ++k) {
      const bool interior = (k > 0 && k < N_ - 1);
      std::array<double, 6> lb{}, ub{}, sc{0.05, 0.05, 0.05, 0.05, 0.05, 0.05};
      lb[0] = interior ? (k == N_ / 2 ? f.clearance_m : 0.0) : -kInf;  // eq. (6)
      ub[0] = kInf;
      lb[1] = interior ? std::sin(f.swing_pitch_range[0]) : -kInf;    // eq. (8)
      ub[1] = interior ? std::sin(f.swing_pitch_range[1]) : kInf;
      lb[2] = interior ? f.foot_separation_min : -kInf;
      ub[2] = kInf;
      for (int i = 0; i < 3; ++i) {                                     // eq. (7)
        const auto& r = i == 0 ? f.torso_x_range : i == 1 ? f.torso_y_range : f.torso_z_range;
        lb[3 + i] = r[0];
        ub[3 + i] = r[1];
      }
      path->add(cols_of<16>({{si.q + kN * k, kN}}), path_fn(&m_, st, sw, g), lb, ub, sc);
    }
    p_.add_constraint(std::move(path));
    // The swing sole lands one step length (v ts) ahead of the stance sole, within tol:
    // with the start above, every step goes from v ts behind to v ts ahead (README).
    auto pl_fn = placement_fn(&m_, st, sw, g, g_.speed_mps);
    auto place = make_block_set<17, 1, 8>(names::kPlacement + std::string("/step") + std::to_string(s), pl_fn);
    place->set_passes(per_leg(0));
    place->add(cols_of<17>({{si.q + kN * (N_ - 1), kN}, {si.ts, 1}}), pl_fn, {-f.start_stance_tol_m},
               {f.start_stance_tol_m}, {0.05});
    p_.add_constraint(std::move(place));
    // eq. (10): mean torso sagittal speed = target, as (x_end - x_0) - v ts = 0.
    speed->add_row({{si.q + kN * (N_ - 1) + dyn::kBaseX, 1.0}, {si.q + dyn::kBaseX, -1.0},
                    {si.ts, -g_.speed_mps}},
                   0.0, 0.0, 0.1);
    if (f.stability_criterion) {
      auto cr = make_block_set<64, 1, 19>(names::kCriterion + std::string("/step") + std::to_string(s),
                                      criterion_fn(&m_));
      cr->set_passes({state_pass<19>(0, true, 0), state_pass<19>(0, false, 0),
                      state_pass<19>(2 * kN, true, 0), state_pass<19>(2 * kN, false, 0)});
      cr->add(cols_of<64>({{si.q, kN}, {si.qd, kN}, {si.q + kN * (N_ - 1), kN}, {si.qd_plus, kN}}),
              criterion_fn(&m_), {-kInf}, {0.0}, {1.0});
      p_.add_constraint(std::move(cr));
    }
  }
  // eq. (10), lateral: zero mean lateral torso speed over the whole motion.
  speed->add_row({{st_.back().q + kN * (N_ - 1) + dyn::kBaseY, 1.0}, {st_[0].q + dyn::kBaseY, -1.0}},
                 0.0, 0.0, 0.1);
  p_.add_constraint(std::move(speed));
  if (f.periodicity) {
    // Ablation (c): stride-to-stride periodicity of the state at step starts, all but x.
    auto per = std::make_unique<LinearSet>(names::kPeriodic);
    for (int s = 0; s + 2 < steps(); ++s)
      for (int j = 0; j < kN; ++j) {
        if (j != dyn::kBaseX)
          per->add_row({{st_[s + 2].q + j, 1.0}, {st_[s].q + j, -1.0}}, 0, 0, 0.1);
        per->add_row({{st_[s + 2].qd + j, 1.0}, {st_[s].qd + j, -1.0}}, 0, 0, 0.1);
      }
    p_.add_constraint(std::move(per));
  }
}

void GaitProblem::add_costs() {
  const Ground g = ground_of(g_.slope_deg);
  if (g_.f.objective == "energy") {
    // The reference energy E (last variable) and E = e(first node): see NodeQuadratureCost.
    energy_ref_ = p_.add_variables("energy_ref", Eigen::VectorXd::Constant(1, -kInf),
                                   Eigen::VectorXd::Constant(1, kInf), Eigen::VectorXd::Zero(1),
                                   Eigen::VectorXd::Constant(1, 100.0));
    auto ref_fn = [e = energy_fn(&m_, g)](const auto* x, auto* y) {
      e(x, y);
      y[0] -= x[2 * kN];
    };
    auto ref = make_block_set<2 * kN + 1, 1, 19, 2 * kN>(names::kEnergyRef, ref_fn);
    ref->set_passes({state_pass<19>(0, true, 0), state_pass<19>(0, false, 0)});
    ref->add_eq(cols_of<2 * kN + 1>({{st_[0].q, kN}, {st_[0].qd, kN}, {energy_ref_, 1}}), ref_fn, 1.0);
    p_.add_constraint(std::move(ref));
    using E = decltype(energy_fn(&m_, g));
    p_.add_cost(std::make_unique<NodeQuadratureCost<E, EnergyNodeHessian<E>>>(
        "energy_change", energy_fn(&m_, g), EnergyNodeHessian<E>{energy_fn(&m_, g), &m_}, this,
        0.01, energy_ref_, 0.0));
  } else {
    using C = decltype(com_vx_fn(&m_));
    p_.add_cost(std::make_unique<NodeQuadratureCost<C>>(
        "speed_mse", com_vx_fn(&m_), DenseNodeHessian<C>{com_vx_fn(&m_)}, this, 1.0, -1,
        g_.speed_mps));
  }
  if (g_.f.torque_regularizer > 0)
    p_.add_cost(std::make_unique<TorqueRegularizer>(this, g_.f.torque_regularizer));
}

}  // namespace cosmos::opt
