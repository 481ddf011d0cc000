// gaitlib_merge: writes the gait-library header from offline_opt's STORED, converged
// solutions (no re-solve) for the gaits of an offline_opt config, plus BOOTSTRAP gaits
// (status "bootstrap_not_optimised") below a speed, for as long as the optimised slow
// gaits cannot be replayed (offline_opt/README.md "Why the optimised library does not
// walk in the controller"). Each stored gait is accepted only if its report.json entry
// says converged and its unscaled violation, recomputed here from the stored x, is
// <= 1e-6; the export is offline_opt's own (export.cpp gait_data).
//   gaitlib_merge CONFIG.json [--bootstrap-below V] [--out PATH]
// CONFIG: an offline_opt config whose gaits each name warm_start_from (the stored
// <gait>.json); report.json is read from the same folder.
#include <mujoco/mujoco.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bootstrap_gaits.hpp"
#include "export.hpp"
#include "gaitlib_writer.hpp"
#include "run.hpp"

namespace {

using cosmos::opt::GaitOutcome;

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f, nullptr, false);
}

// The report.json entry of gait `name` next to its trajectory file, or null.
nlohmann::json report_entry(const std::string& traj_path, const std::string& name) {
  const auto dir = std::filesystem::path(traj_path).parent_path();
  const nlohmann::json r = read_json((dir / "report.json").string());
  if (r.is_discarded() || !r.contains("gaits")) return nullptr;
  for (const auto& g : r["gaits"])
    if (g.value("name", "") == name) return g;
  return nullptr;
}

// Rebuilds the outcome of a stored solution; "" or a one-line error.
std::string stored_gait(const cosmos::opt::GaitSpec& spec, const cosmos::dyn::RobotModel& m,
                        const cosmos::opt::RobotExtras& ex, cosmos::GaitData* out) {
  if (spec.warm_start_from.empty()) return "gait '" + spec.name + "' has no warm_start_from";
  const nlohmann::json rep = report_entry(spec.warm_start_from, spec.name);
  if (rep.is_null() || !rep.value("converged", false))
    return "gait '" + spec.name + "': report.json beside " + spec.warm_start_from +
           " does not say converged";
  const nlohmann::json t = read_json(spec.warm_start_from);
  cosmos::opt::GaitProblem gp(m, ex, spec);
  if (t.is_discarded() || !t.contains("x") || t["x"].size() != size_t(gp.nlp().n()))
    return "gait '" + spec.name + "': no x of size " + std::to_string(gp.nlp().n()) + " in " +
           spec.warm_start_from;
  const std::vector<double> xv = t["x"].get<std::vector<double>>();
  GaitOutcome o;
  o.spec = spec;
  o.result.x = Eigen::Map<const Eigen::VectorXd>(xv.data(), xv.size());
  o.result.max_violation = gp.nlp().max_violation(xv.data(), &o.result.worst_set);
  if (!(o.result.max_violation <= cosmos::opt::kMaxViolation))
    return "gait '" + spec.name + "': recomputed violation " +
           std::to_string(o.result.max_violation) + " in " + o.result.worst_set;
  o.result.status = rep.value("status", "");
  o.result.iterations = rep.value("iterations", 0);
  o.converged = true;
  o.solution = cosmos::opt::analyse(gp, o.result.x);
  *out = cosmos::opt::gait_data(gp, o);
  return "";
}

std::string utc_now() {
  char b[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

int fail(const std::string& why) {
  std::fprintf(stderr, "gaitlib_merge: %s\n", why.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string cfg_path, out = COSMOS_SOURCE_DIR "/rt_control/gaitlib/cosmos_gaitlib.h";
  double below = 0.45;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
    else if (!std::strcmp(argv[i], "--bootstrap-below") && i + 1 < argc) {
      char* end = nullptr;
      below = std::strtod(argv[++i], &end);
      if (end == argv[i] || *end || !(below >= 0 && below <= 1.5)) {
        std::fprintf(stderr, "gaitlib_merge: --bootstrap-below '%s' is not a speed in [0, 1.5] m/s\n", argv[i]);
        return 2;
      }
    }
    else if (argv[i][0] != '-' && cfg_path.empty()) cfg_path = argv[i];
    else {
      std::fprintf(stderr, "gaitlib_merge: bad argument '%s' (CONFIG.json [--bootstrap-below V] [--out PATH])\n", argv[i]);
      return 2;
    }
  }
  if (cfg_path.empty()) return std::fprintf(stderr, "gaitlib_merge: CONFIG.json is required\n"), 2;
  cosmos::opt::Config cfg;
  cosmos::dyn::RobotModel model;
  cosmos::opt::RobotExtras ex;
  std::string err;
  if (!cosmos::opt::load_config(cfg_path, &cfg, &err) ||
      !cosmos::opt::load_robot(cfg.model, &model, &ex, &err))
    return std::fprintf(stderr, "gaitlib_merge: %s\n", err.c_str()), 2;
  char buf[1000] = "";
  mjModel* mm = mj_loadXML(cfg.sim_model.c_str(), nullptr, buf, sizeof buf);
  if (!mm) return fail("cannot load " + cfg.sim_model + ": " + buf);
  cosmos::BootstrapOptions bo;
  std::vector<cosmos::GaitData> boot, gaits;
  err = cosmos::make_bootstrap_gaits(mm, bo, &boot);
  for (const auto& g : boot)
    if (g.target_speed_mps < below) gaits.push_back(g);
  const size_t n_boot = gaits.size();
  for (size_t i = 0; err.empty() && i < cfg.gaits.size(); ++i) {
    cosmos::GaitData g;
    err = stored_gait(cfg.gaits[i], model, ex, &g);
    if (err.empty()) gaits.push_back(g);
  }
  cosmos::Provenance p;
  p.model_hash = cosmos::model_hash(cfg.sim_model);
  std::ostringstream gen;
  gen << "gaitlib_merge 0.1.0: offline_opt 0.1.0 stored solutions + BOOTSTRAP (NOT optimised) gaits below "
      << below << " m/s";
  p.generator = gen.str();
  p.options_json = "{\"bootstrap\": " + bo.to_json() + ", \"offline_opt_config\": " +
                   nlohmann::json(cfg.text).dump() + "}";
  p.ipopt_version = cosmos::opt::ipopt_version();
  p.created_utc = utc_now();
  if (err.empty()) err = cosmos::write_gaitlib_header(mm, p, gaits, out);
  mj_deleteModel(mm);
  if (!err.empty()) return fail(err);
  std::printf("gaitlib_merge: wrote %zu gaits (%zu bootstrap below %.2f m/s) to %s\n", gaits.size(),
              n_boot, below, out.c_str());
  return 0;
}
