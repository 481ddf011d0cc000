// First derivatives over q of the weighted mass matrix and contact Jacobian, from one
// Dual<16> evaluation of D(q) and J(q): the mixed second derivatives of every row set that
// is linear in q̈, q̇ or a wrench given q (eq. 2's D q̈ - Jᵀ λ, the impact map's
// D (q̇+ - q̇-) - Jᵀ δF and J q̇+). Internal to offline_opt/formulation.
#pragma once

#include <cosmos/dyn/rbd.hpp>

#include "terms.hpp"

namespace cosmos::opt::terms {

// With weights w (16) and wc (6, or nullptr), every output 16 per column, k = the q index:
//   wD[16 j + k]  = sum_i w_i dD_ij / dq_k        (j < 16)
//   wJ[16 c + k]  = sum_i w_i dJ_ci / dq_k        (c < 6)
//   wcJ[16 j + k] = sum_c wc_c dJ_cj / dq_k       (j < 16; only if wc)
inline void mass_contact_derivatives(const dyn::RobotModel& m, const double* q_in, dyn::SiteId site,
                                     const double* w, const double* wc, double* wD, double* wJ,
                                     double* wcJ) {
  using D = dyn::Dual<kN>;
  dyn::VecN<D> q;
  for (int i = 0; i < kN; ++i) q(i) = D::variable(q_in[i], i);
  dyn::MatN<D> M;
  dyn::mass_matrix(m, q, M);
  dyn::Mat6N<D> J;
  dyn::site_jacobian6(m, q, site, J);
  for (int j = 0; j < kN; ++j)
    for (int k = 0; k < kN; ++k) {
      double s = 0;
      for (int i = 0; i < kN; ++i) s += w[i] * M(i, j).d[k];
      wD[kN * j + k] = s;
    }
  for (int c = 0; c < 6; ++c)
    for (int k = 0; k < kN; ++k) {
      double s = 0;
      for (int i = 0; i < kN; ++i) s += w[i] * J(c, i).d[k];
      wJ[kN * c + k] = s;
    }
  if (!wc) return;
  for (int j = 0; j < kN; ++j)
    for (int k = 0; k < kN; ++k) {
      double s = 0;
      for (int c = 0; c < 6; ++c) s += wc[c] * J(c, j).d[k];
      wcJ[kN * j + k] = s;
    }
}

}  // namespace cosmos::opt::terms
