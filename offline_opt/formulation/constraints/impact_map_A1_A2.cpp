// Eqs. (A1)-(A2), the impact map at the end of every step: momentum jump
// D(q)(q̇+ - q̇-) = J_impᵀ δF and J_imp q̇+ = 0 with the landing sole (set "impact_map");
// q̇+ is the next step's q̇ at node 0.
#include "gait_problem.hpp"

#include "blocks.hpp"
#include "terms.hpp"

namespace cosmos::opt {
using namespace terms;
namespace {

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

}  // namespace

void GaitProblem::add_impact_map(int s) {
  const StepIndex& si = st_[s];
  const std::string p = "/step" + std::to_string(s);
  const dyn::SiteId land = sole(!si.left_stance);
  const int qe = si.q + kN * (N_ - 1), qde = si.qd + kN * (N_ - 1);
  auto imp = make_block_set<54, 22, 8, 16>(names::kImpact + p, impact_fn(&m_, land));
  imp->set_passes(per_leg(0));
  imp->add_eq(cols_of<54>({{qe, kN}, {qde, kN}, {si.qd_plus, kN}, {si.imp, 6}}),
              impact_fn(&m_, land), 1.0);
  p_.add_constraint(std::move(imp));
}

}  // namespace cosmos::opt
