// Implementation of rbd.hpp (included at its end; do not include directly).
// All recursions run in world coordinates at each link's origin (joint anchor):
// link i's angular velocity w_i and its origin's linear velocity v_i. Links are ordered
// parent < child, so one forward loop and one backward loop suffice.
#pragma once

#include "cosmos/dyn/detail/small_ops.hpp"

namespace cosmos {
namespace dyn {
namespace detail {

/// Rodrigues: rotation by angle (given as c = cos, s = sin) about the unit axis a.
template <class S>
inline Mat3<S> axis_rotation(const Eigen::Vector3d& a, const S& c, const S& s) {
  const S t = S(1.0) - c;
  Mat3<S> R;
  R(0, 0) = c + t * (a.x() * a.x());
  R(1, 1) = c + t * (a.y() * a.y());
  R(2, 2) = c + t * (a.z() * a.z());
  R(0, 1) = t * (a.x() * a.y()) - s * a.z();
  R(1, 0) = t * (a.x() * a.y()) + s * a.z();
  R(0, 2) = t * (a.x() * a.z()) + s * a.y();
  R(2, 0) = t * (a.x() * a.z()) - s * a.y();
  R(1, 2) = t * (a.y() * a.z()) - s * a.x();
  R(2, 1) = t * (a.y() * a.z()) + s * a.x();
  return R;
}

/// Inverse of a 3x3 matrix by its adjugate (no pivoting branches, so it differentiates).
template <class S>
inline Mat3<S> inverse3(const Mat3<S>& A) {
  Mat3<S> C;
  C(0, 0) = A(1, 1) * A(2, 2) - A(1, 2) * A(2, 1);
  C(0, 1) = A(0, 2) * A(2, 1) - A(0, 1) * A(2, 2);
  C(0, 2) = A(0, 1) * A(1, 2) - A(0, 2) * A(1, 1);
  C(1, 0) = A(1, 2) * A(2, 0) - A(1, 0) * A(2, 2);
  C(1, 1) = A(0, 0) * A(2, 2) - A(0, 2) * A(2, 0);
  C(1, 2) = A(0, 2) * A(1, 0) - A(0, 0) * A(1, 2);
  C(2, 0) = A(1, 0) * A(2, 1) - A(1, 1) * A(2, 0);
  C(2, 1) = A(0, 1) * A(2, 0) - A(0, 0) * A(2, 1);
  C(2, 2) = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
  const S det = A(0, 0) * C(0, 0) + A(0, 1) * C(1, 0) + A(0, 2) * C(2, 0);
  const S inv = S(1.0) / det;
  return C * inv;
}

/// World inertia about the CoM of link i: R Ic R^T.
template <class S>
inline Mat3<S> world_inertia(const Link& L, const Mat3<S>& R) {
  return mulBT(mulc(R, L.inertia_com), R);
}

/// Classical accelerations of every link: angular alpha, origin linear acc. qdd may be
/// null (= 0). a_root is the acceleration of the world (-gravity to include gravity).
template <class S>
void acceleration_pass(const RobotModel& m, const Kinematics<S>& k, const VecN<S>& qd,
                       const VecN<S>* qdd, const Vec3<S>& a_root,
                       std::array<Vec3<S>, kNv>& alpha, std::array<Vec3<S>, kNv>& acc,
                       unsigned links = kAllLinks) {
  const Vec3<S> zero = Vec3<S>::Zero();
  for (int i = 0; i < kNv; ++i) {
    if (!(links >> i & 1u)) continue;
    const Link& L = m.links[i];
    const int P = L.parent;
    const Vec3<S>& wP = P < 0 ? zero : k.w[P];
    const Vec3<S>& vP = P < 0 ? zero : k.v[P];
    const Vec3<S>& alP = P < 0 ? zero : alpha[P];
    const Vec3<S>& aP = P < 0 ? a_root : acc[P];
    const Vec3<S> r = P < 0 ? Vec3<S>(k.p[i]) : Vec3<S>(k.p[i] - k.p[P]);
    acc[i] = aP + cross(alP, r) + cross(wP, Vec3<S>(k.v[i] - vP));
    const Vec3<S> wxs = cross(wP, k.axis[i]) * qd[i];
    if (L.type == JointType::kHinge) {
      alpha[i] = alP + wxs;
      if (qdd) alpha[i] += k.axis[i] * (*qdd)[i];
    } else {
      alpha[i] = alP;
      acc[i] += wxs;
      if (qdd) acc[i] += k.axis[i] * (*qdd)[i];
    }
  }
}

template <class S>
inline Vec3<S> link_com_world(const RobotModel& m, const Kinematics<S>& k, int i) {
  return mulc(k.R[i], m.links[i].com);
}

/// R = Rf * Rot(e_a, angle) for a coordinate axis a, using only the two columns it mixes.
template <class S>
inline void rotate_about_coordinate_axis(const Mat3<S>& Rf, int a, const S& c, const S& s,
                                         Mat3<S>& R) {
  const int b = (a + 1) % 3, d = (a + 2) % 3;
  R.col(a) = Rf.col(a);
  R.col(b) = Rf.col(b) * c + Rf.col(d) * s;
  R.col(d) = Rf.col(d) * c - Rf.col(b) * s;
}

}  // namespace detail

// --- kinematics -------------------------------------------------------------------------
inline unsigned with_ancestors(const RobotModel& m, unsigned links) {
  for (int i = kNv - 1; i >= 0; --i)  // parents come first: one sweep down
    if ((links >> i & 1u) && m.links[i].parent >= 0) links |= 1u << m.links[i].parent;
  return links;
}

template <class S>
void forward_kinematics(const RobotModel& m, const VecN<S>& q, Kinematics<S>& k, unsigned links) {
  using std::cos;
  using std::sin;
  for (int i = 0; i < kNv; ++i) {
    if (!(links >> i & 1u)) continue;
    const Link& L = m.links[i];
    // Fixed part: parent frame composed with (rot_in_parent, pos_in_parent).
    Mat3<S> Rf;
    Vec3<S> pf;
    if (L.parent < 0) {
      Rf = L.rot_in_parent.template cast<S>();
      pf = L.pos_in_parent.template cast<S>();
    } else {
      const Mat3<S>& RP = k.R[L.parent];
      if (L.rot_identity) Rf = RP; else Rf = detail::mulc(RP, L.rot_in_parent);
      if (L.pos_zero) pf = k.p[L.parent]; else pf = k.p[L.parent] + detail::mulc(RP, L.pos_in_parent);
    }
    if (L.axis_index >= 0) k.axis[i] = Rf.col(L.axis_index); else k.axis[i] = detail::mulc(Rf, L.axis);
    const S qi = q[i] - L.q0;
    if (L.type == JointType::kHinge) {
      const S c = cos(qi), s = sin(qi);
      if (L.axis_index >= 0)
        detail::rotate_about_coordinate_axis(Rf, L.axis_index, c, s, k.R[i]);
      else
        k.R[i] = detail::mul(Rf, detail::axis_rotation<S>(L.axis, c, s));
      k.p[i] = pf;
    } else {
      k.R[i] = Rf;
      k.p[i] = pf + k.axis[i] * qi;
    }
  }
  k.has_velocity = false;
}

template <class S, class T>
void forward_velocity(const RobotModel& m, const VecN<T>& qd, Kinematics<S>& k, unsigned links) {
  for (int i = 0; i < kNv; ++i) {
    if (!(links >> i & 1u)) continue;
    const Link& L = m.links[i];
    const int P = L.parent;
    if (P < 0) {
      k.w[i].setZero();
      k.v[i].setZero();
    } else {
      k.w[i] = k.w[P];
      k.v[i] = k.v[P] + detail::cross(k.w[P], Vec3<S>(k.p[i] - k.p[P]));
    }
    if (L.type == JointType::kHinge)
      k.w[i] += k.axis[i] * qd[i];
    else
      k.v[i] += k.axis[i] * qd[i];
  }
  k.has_velocity = true;
}

template <class S>
Vec3<S> site_position_k(const RobotModel& m, const Kinematics<S>& k, SiteId s) {
  const Site& st = m.sites[s];
  return k.p[st.link] + detail::mulc(k.R[st.link], st.pos);
}
template <class S>
Vec3<S> site_position(const RobotModel& m, const VecN<S>& q, SiteId s) {
  Kinematics<S> k;
  forward_kinematics(m, q, k);
  return site_position_k(m, k, s);
}

template <class S>
Mat3<S> site_rotation_k(const RobotModel& m, const Kinematics<S>& k, SiteId s) {
  const Site& st = m.sites[s];
  return detail::mulc(k.R[st.link], st.rot);
}
template <class S>
Mat3<S> site_rotation(const RobotModel& m, const VecN<S>& q, SiteId s) {
  Kinematics<S> k;
  forward_kinematics(m, q, k);
  return site_rotation_k(m, k, s);
}

template <class S>
void site_jacobian_k(const RobotModel& m, const Kinematics<S>& k, SiteId s, Mat3N<S>& Jp,
                     Mat3N<S>& Jr) {
  Jp.setZero();
  Jr.setZero();
  const Vec3<S> ps = site_position_k(m, k, s);
  for (int j = m.sites[s].link; j >= 0; j = m.links[j].parent) {
    if (m.links[j].type == JointType::kHinge) {
      Jr.col(j) = k.axis[j];
      Jp.col(j) = detail::cross(k.axis[j], Vec3<S>(ps - k.p[j]));
    } else {
      Jp.col(j) = k.axis[j];
    }
  }
}
template <class S>
void site_jacobian(const RobotModel& m, const VecN<S>& q, SiteId s, Mat3N<S>& Jp, Mat3N<S>& Jr) {
  Kinematics<S> k;
  forward_kinematics(m, q, k);
  site_jacobian_k(m, k, s, Jp, Jr);
}
template <class S>
void site_jacobian6(const RobotModel& m, const VecN<S>& q, SiteId s, Mat6N<S>& J) {
  Mat3N<S> Jp, Jr;
  site_jacobian(m, q, s, Jp, Jr);
  J.template topRows<3>() = Jp;
  J.template bottomRows<3>() = Jr;
}

template <class S>
void site_velocity_k(const RobotModel& m, const Kinematics<S>& k, SiteId s, Vec3<S>& lin,
                     Vec3<S>& ang) {
  const Site& st = m.sites[s];
  const Vec3<S> r = detail::mulc(k.R[st.link], st.pos);
  ang = k.w[st.link];
  lin = k.v[st.link] + detail::cross(ang, r);
}
template <class S>
void site_velocity(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd, SiteId s,
                   Vec3<S>& lin, Vec3<S>& ang) {
  Kinematics<S> k;
  forward_kinematics(m, q, k);
  forward_velocity(m, qd, k);
  site_velocity_k(m, k, s, lin, ang);
}

template <class S>
void site_jdot_qdot(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd, SiteId s,
                    Vec3<S>& lin, Vec3<S>& ang) {
  Kinematics<S> k;
  forward_kinematics(m, q, k);
  forward_velocity(m, qd, k);
  site_jdot_qdot_k(m, k, qd, s, lin, ang);
}
template <class S>
void site_jdot_qdot_k(const RobotModel& m, const Kinematics<S>& k, const VecN<S>& qd, SiteId s,
                      Vec3<S>& lin, Vec3<S>& ang) {
  std::array<Vec3<S>, kNv> alpha, acc;
  detail::acceleration_pass(m, k, qd, static_cast<const VecN<S>*>(nullptr), Vec3<S>(Vec3<S>::Zero()),
                            alpha, acc);
  const Site& st = m.sites[s];
  const Vec3<S> r = detail::mulc(k.R[st.link], st.pos);
  const Vec3<S>& w = k.w[st.link];
  ang = alpha[st.link];
  lin = acc[st.link] + detail::cross(ang, r) + detail::cross(w, detail::cross(w, r));
}

// --- dynamics ---------------------------------------------------------------------------
template <class S>
void mass_matrix_k(const RobotModel& m, const Kinematics<S>& k, MatN<S>& M) {
  // Composite rigid bodies about o = link 0's origin (keeps the numbers small):
  // subtree mass mc, first moment hc = Σ m c, rotational inertia Ic about o.
  const Vec3<S> o = k.p[0];
  std::array<double, kNv> mc;
  std::array<Vec3<S>, kNv> hc;
  std::array<Mat3<S>, kNv> Ic;
  for (int i = 0; i < kNv; ++i) {
    const Link& L = m.links[i];
    mc[i] = L.mass;
    if (L.mass > 0) {
      const Vec3<S> c = k.p[i] - o + detail::link_com_world(m, k, i);
      hc[i] = c * L.mass;
      Ic[i] = detail::world_inertia(L, k.R[i]);
      const S cc = c.squaredNorm();
      Ic[i] -= (c * c.transpose()) * L.mass;
      for (int d = 0; d < 3; ++d) Ic[i](d, d) += cc * L.mass;
    } else {
      hc[i].setZero();
      Ic[i].setZero();
    }
  }
  for (int i = kNv - 1; i >= 0; --i) {
    const int P = m.links[i].parent;
    if (P >= 0) {
      mc[P] += mc[i];
      hc[P] += hc[i];
      Ic[P] += Ic[i];
    }
  }
  M.setZero();
  for (int i = 0; i < kNv; ++i) {
    // Momentum of subtree i under a unit velocity of coordinate i: linear Lm, angular Ho
    // about o.
    const Vec3<S>& s = k.axis[i];
    Vec3<S> Lm, Ho;
    if (m.links[i].type == JointType::kHinge) {
      const Vec3<S> pi = k.p[i] - o;
      Lm = detail::cross(s, Vec3<S>(hc[i] - pi * mc[i]));
      Ho = detail::mul(Ic[i], s) - detail::cross(hc[i], detail::cross(s, pi));
    } else {
      Lm = s * mc[i];
      Ho = detail::cross(hc[i], s);
    }
    for (int j = i; j >= 0; j = m.links[j].parent) {
      S Mij;
      if (m.links[j].type == JointType::kHinge)
        Mij = detail::dot(k.axis[j], Vec3<S>(Ho - detail::cross(Vec3<S>(k.p[j] - o), Lm)));
      else
        Mij = detail::dot(k.axis[j], Lm);
      M(i, j) = Mij;
      M(j, i) = Mij;
    }
    M(i, i) += m.links[i].armature;
  }
}
template <class S>
void mass_matrix(const RobotModel& m, const VecN<S>& q, MatN<S>& M) {
  Kinematics<S> k;
  forward_kinematics(m, q, k);
  mass_matrix_k(m, k, M);
}

template <class S>
void inverse_dynamics_k(const RobotModel& m, const Kinematics<S>& k, const VecN<S>& qd,
                        const VecN<S>& qdd, VecN<S>& tau) {
  std::array<Vec3<S>, kNv> alpha, acc, F, N;
  const Vec3<S> a_root = (-m.gravity).template cast<S>();
  detail::acceleration_pass(m, k, qd, &qdd, a_root, alpha, acc);
  for (int i = 0; i < kNv; ++i) {
    const Link& L = m.links[i];
    if (L.mass > 0) {
      // Newton-Euler in the link frame for the inertia, world for the rest.
      const Mat3<S>& R = k.R[i];
      using detail::cross;
      using detail::cmul;
      using detail::mul;
      using detail::mulc;
      const Vec3<S> c = mulc(R, L.com);
      const Vec3<S>& w = k.w[i];
      const Vec3<S> ac = acc[i] + cross(alpha[i], c) + cross(w, cross(w, c));
      const Vec3<S> wl = detail::mulT(R, w);
      const Vec3<S> al = detail::mulT(R, alpha[i]);
      const Vec3<S> Iw = cmul(L.inertia_com, wl);
      const Vec3<S> nl = cmul(L.inertia_com, al) + cross(wl, Iw);
      F[i] = ac * L.mass;
      N[i] = mul(R, nl) + cross(c, F[i]);
    } else {
      F[i].setZero();
      N[i].setZero();
    }
  }
  for (int i = kNv - 1; i >= 0; --i) {
    const Link& L = m.links[i];
    tau[i] = (L.type == JointType::kHinge ? detail::dot(k.axis[i], N[i]) : detail::dot(k.axis[i], F[i])) +
             qdd[i] * L.armature;
    const int P = L.parent;
    if (P >= 0) {
      F[P] += F[i];
      N[P] += N[i] + detail::cross(Vec3<S>(k.p[i] - k.p[P]), F[i]);
    }
  }
}
template <class S>
void inverse_dynamics(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd,
                      const VecN<S>& qdd, VecN<S>& tau) {
  Kinematics<S> k;
  forward_kinematics(m, q, k);
  forward_velocity(m, qd, k);
  inverse_dynamics_k(m, k, qd, qdd, tau);
}
template <class S>
S inverse_dynamics_power(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd,
                         const VecN<S>& qdd, const VecN<double>& lam, unsigned links) {
  using detail::cross;
  using detail::dot;
  const unsigned need = with_ancestors(m, links);
  Kinematics<S> k;
  forward_kinematics(m, q, k, need);
  forward_velocity(m, qd, k, need);
  std::array<Vec3<S>, kNv> alpha, acc, F, nl, c;
  const Vec3<S> a_root = (-m.gravity).template cast<S>();
  detail::acceleration_pass(m, k, qd, &qdd, a_root, alpha, acc, need);
  S power = S(0.0);
  for (int i = 0; i < kNv; ++i) {
    const Link& L = m.links[i];
    if (!(links >> i & 1u)) continue;
    power += qdd[i] * (L.armature * lam[i]);
    if (!(L.mass > 0)) continue;
    // As inverse_dynamics_k: F at the CoG (world), the moment about it in the link frame.
    const Mat3<S>& R = k.R[i];
    c[i] = detail::mulc(R, L.com);
    const Vec3<S>& w = k.w[i];
    F[i] = (acc[i] + cross(alpha[i], c[i]) + cross(w, cross(w, c[i]))) * L.mass;
    const Vec3<S> wl = detail::mulT(R, w);
    nl[i] = detail::cmul(L.inertia_com, detail::mulT(R, alpha[i])) +
            cross(wl, Vec3<S>(detail::cmul(L.inertia_com, wl)));
  }
  forward_velocity(m, lam, k, need);  // k.w, k.v now at the joint rates lam
  for (int i = 0; i < kNv; ++i) {
    if (!(links >> i & 1u) || !(m.links[i].mass > 0)) continue;
    const Vec3<S> vc = k.v[i] + cross(k.w[i], c[i]);
    power += dot(F[i], vc) + dot(nl[i], Vec3<S>(detail::mulT(k.R[i], k.w[i])));
  }
  return power;
}
template <class S>
void bias_forces(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd, VecN<S>& h) {
  const VecN<S> zero = VecN<S>::Zero();
  inverse_dynamics(m, q, qd, zero, h);
}

// --- centre of gravity, energy -----------------------------------------------------------
template <class S>
Vec3<S> com_position(const RobotModel& m, const VecN<S>& q) {
  Kinematics<S> k;
  forward_kinematics(m, q, k);
  Vec3<S> h = Vec3<S>::Zero();
  for (int i = 0; i < kNv; ++i)
    if (m.links[i].mass > 0) h += (k.p[i] + detail::link_com_world(m, k, i)) * m.links[i].mass;
  return h / m.total_mass;
}

template <class S>
void centroidal_k(const RobotModel& m, const Kinematics<S>& k, Centroidal<S>& c) {
  std::array<Vec3<S>, kNv> pc, vc;
  c.mass = m.total_mass;
  c.com.setZero();
  c.vcom.setZero();
  for (int i = 0; i < kNv; ++i) {
    const Link& L = m.links[i];
    if (L.mass <= 0) continue;
    const Vec3<S> r = detail::link_com_world(m, k, i);
    pc[i] = k.p[i] + r;
    vc[i] = k.v[i] + detail::cross(k.w[i], r);
    c.com += pc[i] * L.mass;
    c.vcom += vc[i] * L.mass;
  }
  c.com /= m.total_mass;
  c.vcom /= m.total_mass;
  c.L.setZero();
  c.I.setZero();
  for (int i = 0; i < kNv; ++i) {
    const Link& L = m.links[i];
    if (L.mass <= 0) continue;
    const Mat3<S> Iw = detail::world_inertia(L, k.R[i]);
    const Vec3<S> r = pc[i] - c.com;
    c.L += detail::mul(Iw, k.w[i]) + detail::cross(r, Vec3<S>(vc[i] - c.vcom)) * L.mass;
    c.I += Iw - (r * r.transpose()) * L.mass;
    const S rr = r.squaredNorm() * L.mass;
    for (int d = 0; d < 3; ++d) c.I(d, d) += rr;
  }
  c.omega = detail::mul(detail::inverse3(c.I), c.L);
}
template <class S>
void centroidal(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd, Centroidal<S>& c) {
  Kinematics<S> k;
  forward_kinematics(m, q, k);
  forward_velocity(m, qd, k);
  centroidal_k(m, k, c);
}
template <class S>
Vec3<S> com_velocity(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd) {
  Centroidal<S> c;
  centroidal(m, q, qd, c);
  return c.vcom;
}
template <class S>
S centroidal_kinetic_energy(const Centroidal<S>& c) {
  return 0.5 * c.mass * c.vcom.squaredNorm() + 0.5 * c.omega.dot(c.I * c.omega);
}

template <class S>
S kinetic_energy_k(const RobotModel& m, const Kinematics<S>& k, const VecN<S>& qd) {
  S T = S(0.0);
  for (int i = 0; i < kNv; ++i) {
    const Link& L = m.links[i];
    T += 0.5 * L.armature * qd[i] * qd[i];
    if (L.mass <= 0) continue;
    const Vec3<S> r = detail::link_com_world(m, k, i);
    const Vec3<S> vc = k.v[i] + detail::cross(k.w[i], r);
    const Vec3<S> wl = detail::mulT(k.R[i], k.w[i]);
    const Vec3<S> Iw = detail::cmul(L.inertia_com, wl);
    T += 0.5 * L.mass * detail::dot(vc, vc) + 0.5 * detail::dot(wl, Iw);
  }
  return T;
}
template <class S>
S kinetic_energy(const RobotModel& m, const VecN<S>& q, const VecN<S>& qd) {
  Kinematics<S> k;
  forward_kinematics(m, q, k);
  forward_velocity(m, qd, k);
  return kinetic_energy_k(m, k, qd);
}
template <class S>
S potential_energy(const RobotModel& m, const VecN<S>& q) {
  const Vec3<S> c = com_position(m, q);
  return -m.total_mass * m.gravity.template cast<S>().dot(c);
}

}  // namespace dyn
}  // namespace cosmos
