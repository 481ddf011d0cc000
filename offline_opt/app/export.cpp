#include "export.hpp"

#include <cosmos/dyn/rbd.hpp>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <utility>

namespace cosmos::opt {
namespace {

constexpr int kN = dyn::kNv;
using V16 = Eigen::Matrix<double, kN, 1>;

double pitch_of(const Eigen::Matrix3d& R) { return std::atan2(-R(2, 0), R(0, 0)); }

std::string utc_now() {
  char b[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

}  // namespace

cosmos::GaitData gait_data(const GaitProblem& gp, const GaitOutcome& o, int samples) {
  const dyn::RobotModel& m = gp.model();
  const Eigen::VectorXd& x = o.result.x;
  const int s = exported_step(gp);
  const StepIndex& si = gp.step(s);
  const double asym = mirror_asymmetry_m(gp, x, s);
  if (asym > kMirrorToleranceM)
    std::fprintf(stderr,
                 "offline_opt: warning: gait '%s': exported step %d differs from right-stance "
                 "step %d by %.3f m (CoM / swing-sole x): not mirror-symmetric, the controller "
                 "cannot replay it for both legs\n",
                 o.spec.name.c_str(), s, s - 1, asym);
  cosmos::GaitData g;
  g.name = o.spec.name;
  g.target_speed_mps = o.spec.speed_mps;
  g.achieved_speed_mps = o.solution.achieved_speed_mps;
  g.slope_deg = o.spec.slope_deg;
  g.step_time_s = x(si.ts);
  g.status = o.result.status;
  g.iterations = o.result.iterations;
  g.max_constraint_violation = o.result.max_violation;
  for (const auto& st : o.solution.steps) g.energy_change_per_step_j.push_back(st.dE_k_swing + st.dE_k_impact);
  const Eigen::Vector3d sole0 = dyn::site_position(m, V16(x.segment(si.q, kN)), dyn::kLSole);
  for (int i = 0; i < samples; ++i) {
    const double ph = double(i) / (samples - 1);
    const V16 q = interpolate_q(gp, x, s, ph), qd = interpolate_qd(gp, x, s, ph);
    const Eigen::Matrix<double, 10, 1> u = interpolate_u(gp, x, s, ph);
    const Eigen::Vector3d sw = dyn::site_position(m, q, dyn::kRSole) - sole0;
    const Eigen::Vector3d com = dyn::com_position(m, q) - sole0;
    g.body_x.push_back(q(dyn::kBaseX) - sole0.x());
    g.body_z.push_back(q(dyn::kBaseZ) - sole0.z());
    g.body_pitch.push_back(q(dyn::kBasePitch));
    g.swing_x.push_back(sw.x());
    g.swing_z.push_back(sw.z());
    g.swing_pitch.push_back(pitch_of(dyn::site_rotation(m, q, dyn::kRSole)));
    g.com_x.push_back(com.x());
    g.com_z.push_back(com.z());
    g.swing_y.push_back(sw.y());
    g.com_y.push_back(com.y());
    std::array<double, 10> a{}, b{}, c{};
    for (int j = 0; j < 10; ++j)
      a[j] = q(dyn::kLegOffset + j), b[j] = qd(dyn::kLegOffset + j), c[j] = u(j);
    g.q.push_back(a);
    g.qd.push_back(b);
    g.tau.push_back(c);
  }
  return g;
}

std::string export_header(const Config& cfg, const dyn::RobotModel& m, const RobotExtras& ex,
                          const std::vector<GaitOutcome>& out) {
  std::vector<cosmos::GaitData> gaits;
  for (const auto& o : out) {
    if (!o.spec.export_gait) continue;
    if (!o.converged) return "gait '" + o.spec.name + "' did not converge: not exported";
    GaitProblem gp(m, ex, o.spec);
    gaits.push_back(gait_data(gp, o));
  }
  if (gaits.empty()) return "no gait marked for export";
  char buf[1000] = "";
  mjModel* mm = mj_loadXML(cfg.sim_model.c_str(), nullptr, buf, sizeof buf);
  if (!mm) return "cannot load " + cfg.sim_model + ": " + buf;
  cosmos::Provenance prov;
  prov.model_hash = cosmos::model_hash(cfg.sim_model);
  prov.generator = "offline_opt 0.1.0";
  prov.options_json = cfg.text;
  prov.ipopt_version = ipopt_version();
  prov.created_utc = utc_now();
  // Names the config, not a bootstrap tool: re-running it is the only way to get these gaits.
  const std::string base = cfg.path.substr(cfg.path.find_last_of('/') + 1);
  prov.regenerate = "offline_opt " + base + " (run in offline_opt/configs; see gaitlib/README.md)";
  const std::string err = cosmos::write_gaitlib_header(mm, prov, gaits, cfg.header_out);
  mj_deleteModel(mm);
  return err;
}

}  // namespace cosmos::opt
