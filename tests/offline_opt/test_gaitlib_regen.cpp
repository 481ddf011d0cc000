// The issue's "a test regenerates at least one gait and checks it agrees with the
// committed one": one library gait is re-solved through the real program path
// (config -> GaitProblem -> Ipopt -> export) as the library run solved it: with
// library.json's options, warm-started (x and multipliers) from its neighbour's stored
// solution (offline_opt/results/library/level_0.20.json, the gait before it in
// library.json). Its exported step is compared with (1) the export of its own stored
// solution and (2) the committed header's gait of the same name, when the committed
// header holds optimised gaits (if it holds another generator's gaits, (2) is skipped,
// saying so). library_from_results.json, which exports the committed header, must state
// the same formulation and Hessian as library.json (checked below).
//
// Measured 2026-12-13 on the machine that ran the library: 11 iterations (the library run
// took 11), ~1.3 s, and the export agrees with the stored one to rounding (largest
// difference 2.6e-10 N m in a torque, 1e-10 rad/s in a rate). Our evaluations are bit-identical for any thread count (nlp.hpp), but another
// machine's BLAS kernels round MUMPS differently, so kTol leaves room: restarted from its
// own stored solution the gait moves by at most 1.7e-6 m, 5.8e-5 rad, 6.8e-4 rad/s,
// 1.4e-3 N m; kTol is far above that and far below what a change of model, formulation
// or exporter does (the torque regulariser 1e-5 -> 1e-4 moved step times by up to 26 ms
// and the soles by centimetres; the foot-placement tolerance 0.05 -> 0.02 m likewise).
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
const char* const kFrom = "level_0.20";  // its neighbour: the library run started it there

struct Tol {
  double pos_m = 1e-3, angle_rad = 5e-3, rate_rad_s = 0.1, torque_nm = 0.3, time_s = 5e-4;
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
  spec.warm_start_from = src + "/offline_opt/results/library/" + kFrom + ".json";
  cfg.gaits = {spec};
  cfg.header_out.clear();
  cfg.evaluate_only = false;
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
  const std::string stored = src + "/offline_opt/results/library/" + kGait + ".json";
  std::ifstream f(stored);
  const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
  if (j.is_discarded() || !j.contains("x")) return r.why = "cannot read " + stored, r;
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
  EXPECT_LE(max_diff(a.swing_y, b.swing_y, n), kTol.pos_m);
  EXPECT_LE(max_diff(a.com_y, b.com_y, n), kTol.pos_m);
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
    GTEST_SKIP() << "SKIPPED: the committed gaitlib/include/cosmos_gaitlib.h holds "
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
  c.swing_y.assign(h.swing_y, h.swing_y + n);
  c.com_y.assign(h.com_y, h.com_y + n);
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
  EXPECT_TRUE(fresh == without_created(src + "/gaitlib/include/cosmos_gaitlib.h"))
      << "regenerate: (cd offline_opt/configs && ../../build/offline_opt/app/offline_opt "
         "library_from_results.json --out /tmp/lib)";
}

// The committed header's provenance is library_from_results.json's text; the stored
// solutions come from library.json. Both must describe the same problem, or the header
// says one thing and holds another (and the regeneration above, which uses library.json,
// would compare against solutions of a different problem).
TEST(GaitlibRegenTest, HeaderExporterStatesTheLibrarysFormulation) {
  const std::string src = COSMOS_SRC;
  Config lib, exp;
  std::string why;
  ASSERT_TRUE(load_config(src + "/offline_opt/configs/library.json", &lib, &why)) << why;
  ASSERT_TRUE(load_config(src + "/offline_opt/configs/library_from_results.json", &exp, &why)) << why;
  EXPECT_EQ(exp.hessian, lib.hessian);
  EXPECT_EQ(exp.tol, lib.tol);
  ASSERT_EQ(exp.gaits.size(), lib.gaits.size());
  for (size_t i = 0; i < lib.gaits.size(); ++i) {
    const GaitSpec &a = lib.gaits[i], &b = exp.gaits[i];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.speed_mps, a.speed_mps) << a.name;
    EXPECT_EQ(b.slope_deg, a.slope_deg) << a.name;
    EXPECT_EQ(b.f.steps, a.f.steps) << a.name;
    EXPECT_EQ(b.f.nodes_per_step, a.f.nodes_per_step) << a.name;
    EXPECT_EQ(b.f.transcription, a.f.transcription) << a.name;
    EXPECT_EQ(b.f.regularizer, a.f.regularizer) << a.name;
    EXPECT_EQ(b.f.regularizer_weight, a.f.regularizer_weight) << a.name;
    EXPECT_EQ(b.f.cop_margin_m, a.f.cop_margin_m) << a.name;
    EXPECT_EQ(b.f.energy_form, a.f.energy_form) << a.name;
    EXPECT_EQ(b.f.energy_per_time, a.f.energy_per_time) << a.name;
    EXPECT_EQ(b.f.energy_weight, a.f.energy_weight) << a.name;
    EXPECT_EQ(b.f.knee_min_rad, a.f.knee_min_rad) << a.name;
    EXPECT_EQ(b.f.hip_yaw_max_rad, a.f.hip_yaw_max_rad) << a.name;
    EXPECT_EQ(b.f.yaw_moment_max_m, a.f.yaw_moment_max_m) << a.name;
    EXPECT_EQ(b.f.torso_roll_yaw_max, a.f.torso_roll_yaw_max) << a.name;
    EXPECT_EQ(b.f.start_stance_tol_m, a.f.start_stance_tol_m) << a.name;
    EXPECT_EQ(b.f.objective, a.f.objective) << a.name;
    EXPECT_EQ(b.f.stability_criterion, a.f.stability_criterion) << a.name;
    EXPECT_EQ(b.f.periodicity, a.f.periodicity) << a.name;
    EXPECT_EQ(b.f.clearance_m, a.f.clearance_m) << a.name;
    EXPECT_EQ(b.f.friction_mu, a.f.friction_mu) << a.name;
    EXPECT_EQ(b.f.stance_constraint, a.f.stance_constraint) << a.name;
  }
}
