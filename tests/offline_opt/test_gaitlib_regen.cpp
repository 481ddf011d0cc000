// The issue's "a test regenerates at least one gait and checks it agrees with the
// committed one": one library gait is re-solved through the real program path
// (config -> GaitProblem -> Ipopt -> export), warm-started from its stored solution
// (offline_opt/results/library/<gait>.json, x and multipliers), and its exported step
// is compared with (1) the stored solution's export and (2) the committed header's gait
// of the same name, when the committed header holds optimised gaits (if it holds
// another generator's gaits, (2) is skipped, saying so).
//
// The re-solve runs Ipopt from the stored primal-dual point with the library's options
// but a 10x looser optimality tolerance (kRegenTol): at the restart Ipopt's dual
// infeasibility is already ~1e-2 unscaled (the stored point met tol 1e-4 only after
// Ipopt's own dual scaling), and the energy objective is flat in some directions, so a
// tol-1e-4 re-solve wanders (measured on level_0.30: 111 iterations, node q up to 0.011
// rad and torques up to 0.68 N m away). With kRegenTol it takes 24 iterations (~2 s CPU)
// and moves the exported step by at most (measured 2026-12-13): step time 4.3e-4 s,
// positions 7.4e-4 m, pitch and joint angles 4.7e-3 rad, joint rates 0.10 rad/s, torques
// 0.43 N m. kTol is ~3x that. A change of model, formulation or exporter moves far more
// (the foot-placement tolerance 0.05 -> 0.02 m alone moved the soles by centimetres) or
// stops the re-solve from converging at all.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "config.hpp"
#include "export.hpp"
#include "run.hpp"
#include "solution.hpp"

extern "C" {
#include "cosmos_gaitlib.h"
}

using namespace cosmos::opt;

namespace {

const char* const kGait = "level_0.30";  // a controller speed; re-converges in seconds
// Ipopt's scaled optimality tolerance for the re-solve: 10x the library's 1e-4 (README).
constexpr double kRegenTol = 1e-3;

struct Tol {
  double pos_m = 2e-3, angle_rad = 1.5e-2, rate_rad_s = 0.3, torque_nm = 1.5, time_s = 1.5e-3;
};
const Tol kTol;

// One library gait, re-solved from the stored solution; and the stored solution itself.
struct Regen {
  bool ok = false;
  std::string why;
  GaitOutcome out;
  cosmos::GaitData regen, stored;
};

Regen run_regen() {
  Regen r;
  const std::string src = COSMOS_SRC;
  Config cfg;
  if (!load_config(src + "/offline_opt/configs/library.json", &cfg, &r.why)) return r;
  GaitSpec spec;
  for (const auto& g : cfg.gaits)
    if (g.name == kGait) spec = g;
  if (spec.name.empty()) return r.why = std::string("no gait ") + kGait + " in library.json", r;
  spec.warm_start = "none";
  spec.warm_start_from = src + "/offline_opt/results/library/" + kGait + ".json";
  cfg.gaits = {spec};
  cfg.header_out.clear();
  cfg.evaluate_only = false;
  // The stored library was solved with L-BFGS and torque regulariser 1e-5, which
  // library_from_results.json (its exporter) records; library.json's defaults are now the
  // exact Hessian and 1e-4 (offline_opt/README.md), which lead elsewhere from that point.
  Config stored_cfg;
  if (!load_config(src + "/offline_opt/configs/library_from_results.json", &stored_cfg, &r.why))
    return r;
  cfg.hessian = stored_cfg.hessian;
  for (const auto& g : stored_cfg.gaits)
    if (g.name == kGait) cfg.gaits[0].f = g.f;
  cfg.tol = kRegenTol;
  cfg.max_iter = 200;
  static cosmos::dyn::RobotModel m;
  RobotExtras ex;
  if (!load_robot(cfg.model, &m, &ex, &r.why)) return r;
  std::vector<GaitOutcome> outs = run_all(cfg, m, ex);
  if (outs.size() != 1 || !outs[0].warm) return r.why = "stored solution not used", r;
  r.out = outs[0];
  GaitProblem gp(m, ex, spec);
  r.regen = gait_data(gp, r.out);
  // The stored solution exported as the library run exported it.
  GaitOutcome st = r.out;
  std::ifstream f(spec.warm_start_from);
  const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
  if (j.is_discarded() || !j.contains("x")) return r.why = "cannot read " + spec.warm_start_from, r;
  const std::vector<double> x = j["x"].get<std::vector<double>>();
  st.result.x = Eigen::Map<const Eigen::VectorXd>(x.data(), x.size());
  st.solution = analyse(gp, st.result.x);
  r.stored = gait_data(gp, st);
  r.ok = true;
  return r;
}

const Regen& regen() {
  static const Regen r = run_regen();
  return r;
}

// Largest |a - b| over one trajectory array.
template <class A, class B>
double max_diff(const A& a, const B& b, int n) {
  double d = 0;
  for (int i = 0; i < n; ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

template <class A, class B>
double max_diff_joints(const A& a, const B& b, int n) {
  double d = 0;
  for (int i = 0; i < n; ++i) d = std::max(d, max_diff(a[i], b[i], 10));
  return d;
}

// Every exported array of a and b within kTol (both at the same phase samples).
void expect_same(const cosmos::GaitData& a, const cosmos::GaitData& b) {
  const int n = static_cast<int>(a.body_x.size());
  ASSERT_EQ(b.body_x.size(), a.body_x.size());
  EXPECT_LE(std::abs(a.step_time_s - b.step_time_s), kTol.time_s);
  EXPECT_LE(max_diff(a.body_x, b.body_x, n), kTol.pos_m);
  EXPECT_LE(max_diff(a.body_z, b.body_z, n), kTol.pos_m);
  EXPECT_LE(max_diff(a.swing_x, b.swing_x, n), kTol.pos_m);
  EXPECT_LE(max_diff(a.swing_z, b.swing_z, n), kTol.pos_m);
  EXPECT_LE(max_diff(a.com_x, b.com_x, n), kTol.pos_m);
  EXPECT_LE(max_diff(a.body_pitch, b.body_pitch, n), kTol.angle_rad);
  EXPECT_LE(max_diff(a.swing_pitch, b.swing_pitch, n), kTol.angle_rad);
  EXPECT_LE(max_diff_joints(a.q, b.q, n), kTol.angle_rad);
  EXPECT_LE(max_diff_joints(a.qd, b.qd, n), kTol.rate_rad_s);
  EXPECT_LE(max_diff_joints(a.tau, b.tau, n), kTol.torque_nm);
}

}  // namespace

TEST(GaitlibRegenTest, StoredLibraryGaitReconvergesUnderTheCurrentFormulation) {
  const Regen& r = regen();
  ASSERT_TRUE(r.ok) << r.why;
  EXPECT_TRUE(r.out.converged) << r.out.result.status << ", violation " << r.out.result.max_violation
                               << " in " << r.out.result.worst_set;
  EXPECT_LE(r.out.result.max_violation, kMaxViolation);
  std::printf("regenerated %s: %s, %d iterations, %.2f s\n", kGait, r.out.result.status.c_str(),
              r.out.result.iterations, r.out.result.solve_time_s);
}

TEST(GaitlibRegenTest, RegeneratedGaitMatchesTheStoredSolutionExport) {
  const Regen& r = regen();
  ASSERT_TRUE(r.ok) << r.why;
  expect_same(r.regen, r.stored);
}

TEST(GaitlibRegenTest, RegeneratedGaitMatchesTheCommittedHeader) {
  if (std::strncmp(RTC_GAITLIB_GENERATOR, "offline_opt", 11) != 0)
    GTEST_SKIP() << "SKIPPED: the committed rt_control/gaitlib/cosmos_gaitlib.h holds "
                 << RTC_GAITLIB_GENERATOR << ", not optimised gaits: nothing to compare";
  int idx = -1;
  for (int i = 0; i < RTC_GAIT_COUNT; ++i)
    if (std::strcmp(rtc_gaitlib_provenance[i].name, kGait) == 0) idx = i;
  ASSERT_GE(idx, 0) << "the committed header has no gait " << kGait;
  const Regen& r = regen();
  ASSERT_TRUE(r.ok) << r.why;
  const rtc_gait& h = rtc_gaitlib_gaits[idx];
  cosmos::GaitData c = r.regen;  // header arrays into the same shape
  const int n = RTC_GAIT_NPHASE;
  ASSERT_EQ(static_cast<int>(r.regen.body_x.size()), n) << "exporter and header resolution differ";
  c.step_time_s = h.step_time;
  c.body_x.assign(h.body_x, h.body_x + n);
  c.body_z.assign(h.body_z, h.body_z + n);
  c.body_pitch.assign(h.body_pitch, h.body_pitch + n);
  c.swing_x.assign(h.swing_x, h.swing_x + n);
  c.swing_z.assign(h.swing_z, h.swing_z + n);
  c.swing_pitch.assign(h.swing_pitch, h.swing_pitch + n);
  c.com_x.assign(h.com_x, h.com_x + n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 10; ++j) c.q[i][j] = h.q[i][j], c.qd[i][j] = h.qd[i][j], c.tau[i][j] = h.tau[i][j];
  expect_same(r.regen, c);
}

// The committed header is exactly what offline_opt exports from the committed stored
// solutions (library_from_results.json, evaluate_only: no solve), byte for byte but for
// its creation time: the one committed generated file can be rebuilt from git.
TEST(GaitlibRegenTest, CommittedHeaderIsWhatTheStoredLibraryExports) {
  if (std::strncmp(RTC_GAITLIB_GENERATOR, "offline_opt", 11) != 0)
    GTEST_SKIP() << "SKIPPED: the committed header comes from " << RTC_GAITLIB_GENERATOR;
  const std::string src = COSMOS_SRC;
  Config cfg;
  std::string why;
  ASSERT_TRUE(load_config(src + "/offline_opt/configs/library_from_results.json", &cfg, &why)) << why;
  ASSERT_TRUE(cfg.evaluate_only);
  cfg.header_out = ::testing::TempDir() + "/cosmos_gaitlib_reexport_test.h";
  std::remove(cfg.header_out.c_str());
  static cosmos::dyn::RobotModel m;
  RobotExtras ex;
  ASSERT_TRUE(load_robot(cfg.model, &m, &ex, &why)) << why;
  const std::vector<GaitOutcome> out = run_all(cfg, m, ex);
  for (const auto& o : out) ASSERT_TRUE(o.converged) << o.spec.name << ": " << o.result.status;
  ASSERT_EQ(export_header(cfg, m, ex, out), "");
  auto without_created = [](const std::string& path) {
    std::ifstream in(path);
    std::string line, text;
    while (std::getline(in, line))
      if (line.find("RTC_GAITLIB_CREATED_UTC") == std::string::npos) text += line + "\n";
    return text;
  };
  const std::string fresh = without_created(cfg.header_out);
  ASSERT_FALSE(fresh.empty());
  // The options text names the config's own header_out: compare with the committed path.
  EXPECT_TRUE(fresh == without_created(src + "/rt_control/gaitlib/cosmos_gaitlib.h"))
      << "regenerate: (cd offline_opt/configs && ../../build/offline_opt/nlp/offline_opt "
         "library_from_results.json --out /tmp/lib)";
}
