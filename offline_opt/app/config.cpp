#include "config.hpp"

#include <nlohmann/json.hpp>

#include <climits>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace cosmos::opt {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct Bad {
  std::string msg;
};

void only_keys(const json& j, const std::set<std::string>& allowed, const std::string& where) {
  if (!j.is_object()) throw Bad{where + " must be a JSON object"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!allowed.count(it.key())) throw Bad{"unknown key '" + it.key() + "' in " + where};
}

double num(const json& j, const std::string& k, const std::string& where) {
  if (!j.at(k).is_number()) throw Bad{where + "." + k + " must be a number"};
  const double v = j.at(k).get<double>();
  if (!std::isfinite(v)) throw Bad{where + "." + k + " must be finite"};
  return v;
}

template <class T>
void get(const json& j, const std::string& k, T* v, const std::string& where) {
  if (!j.contains(k)) return;
  if constexpr (std::is_same_v<T, bool>) {
    if (!j.at(k).is_boolean()) throw Bad{where + "." + k + " must be true or false"};
    *v = j.at(k).get<bool>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.at(k).is_string()) throw Bad{where + "." + k + " must be a string"};
    *v = j.at(k).get<std::string>();
  } else if constexpr (std::is_same_v<T, int>) {
    // Read at full width and range-checked: get<int>() would wrap 4294967305 to 9.
    const json& x = j.at(k);
    if (!x.is_number_integer()) throw Bad{where + "." + k + " must be an integer"};
    const bool fits = x.is_number_unsigned()
                          ? x.get<std::uint64_t>() <= std::uint64_t(INT_MAX)
                          : x.get<std::int64_t>() >= INT_MIN && x.get<std::int64_t>() <= INT_MAX;
    if (!fits) throw Bad{where + "." + k + " is out of range: " + x.dump()};
    *v = x.get<int>();
  } else if constexpr (std::is_same_v<T, std::array<double, 2>>) {
    const json& a = j.at(k);
    if (!a.is_array() || a.size() != 2 || !a[0].is_number() || !a[1].is_number())
      throw Bad{where + "." + k + " must be [min, max]"};
    *v = {a[0].get<double>(), a[1].get<double>()};
    if (!((*v)[0] <= (*v)[1]))
      throw Bad{where + "." + k + ": inverted bounds [" + std::to_string((*v)[0]) + ", " +
                std::to_string((*v)[1]) + "]"};
  } else {
    *v = num(j, k, where);
  }
}

// The keys a config may hold at its top level, in "formulation" and in a gait (with the
// formulation's): the one list (cosmos_sweep reads it through --list-config-keys).
const std::set<std::string> kConfigKeys = {
    "model", "sim_model", "header_out", "hessian", "max_iter", "tol", "max_cpu_time_s",
    "timing_statistics", "lbfgs_memory", "mu_strategy", "print_level", "accuracy_check",
    "evaluate_only", "ipopt_options", "threads", "formulation", "gaits"};
const std::set<std::string> kGaitOnlyKeys = {"name", "speed_mps", "slope_deg", "export",
                                             "warm_start", "warm_start_from"};
const std::set<std::string> kFormKeys = {
    "steps", "nodes_per_step", "transcription", "step_time_range", "clearance_m",
    "friction_mu", "torso_x_range", "torso_y_range", "torso_z_range", "swing_pitch_range",
    "torso_pitch_max", "torso_roll_yaw_max", "foot_separation_min", "start_stance_tol_m", "impact_force_max",
    "stance_force_max", "cop_in_sole", "stance_constraint", "stability_criterion", "objective", "periodicity",
    "regularizer", "regularizer_weight", "energy_form", "energy_per_time", "energy_weight", "cop_margin_m",
    "knee_min_rad", "hip_yaw_max_rad", "yaw_moment_max_m", "mirror_steps"};

void parse_form(const json& j, FormulationOptions* f, const std::string& w) {
  get(j, "steps", &f->steps, w);
  get(j, "nodes_per_step", &f->nodes_per_step, w);
  get(j, "transcription", &f->transcription, w);
  std::array<double, 2> st{f->step_time_min, f->step_time_max};
  get(j, "step_time_range", &st, w);
  f->step_time_min = st[0];
  f->step_time_max = st[1];
  get(j, "clearance_m", &f->clearance_m, w);
  get(j, "friction_mu", &f->friction_mu, w);
  get(j, "torso_x_range", &f->torso_x_range, w);
  get(j, "torso_y_range", &f->torso_y_range, w);
  get(j, "torso_z_range", &f->torso_z_range, w);
  get(j, "swing_pitch_range", &f->swing_pitch_range, w);
  get(j, "torso_pitch_max", &f->torso_pitch_max, w);
  get(j, "torso_roll_yaw_max", &f->torso_roll_yaw_max, w);
  get(j, "foot_separation_min", &f->foot_separation_min, w);
  get(j, "start_stance_tol_m", &f->start_stance_tol_m, w);
  get(j, "impact_force_max", &f->impact_force_max, w);
  get(j, "stance_force_max", &f->stance_force_max, w);
  get(j, "cop_in_sole", &f->cop_in_sole, w);
  get(j, "stance_constraint", &f->stance_constraint, w);
  get(j, "stability_criterion", &f->stability_criterion, w);
  get(j, "objective", &f->objective, w);
  get(j, "periodicity", &f->periodicity, w);
  get(j, "regularizer", &f->regularizer, w);
  get(j, "regularizer_weight", &f->regularizer_weight, w);
  get(j, "energy_form", &f->energy_form, w);
  get(j, "energy_per_time", &f->energy_per_time, w);
  get(j, "energy_weight", &f->energy_weight, w);
  get(j, "cop_margin_m", &f->cop_margin_m, w);
  get(j, "knee_min_rad", &f->knee_min_rad, w);
  get(j, "hip_yaw_max_rad", &f->hip_yaw_max_rad, w);
  get(j, "yaw_moment_max_m", &f->yaw_moment_max_m, w);
  get(j, "mirror_steps", &f->mirror_steps, w);
}

void check_form(const FormulationOptions& f, const std::string& w) {
  if (f.steps < 1 || f.steps > 8) throw Bad{w + ".steps must be in 1..8"};
  if (f.nodes_per_step < 3 || f.nodes_per_step > 41)
    throw Bad{w + ".nodes_per_step must be in 3..41"};
  if (f.nodes_per_step % 2 == 0)
    throw Bad{w + ".nodes_per_step must be odd (tau = 0 must be a node for eq. 6)"};
  if (f.transcription != "lgl" && f.transcription != "lgl-q" && f.transcription != "lgl-q-qdd" &&
      f.transcription != "hermite-simpson")
    throw Bad{w + ".transcription must be \"lgl\", \"lgl-q\", \"lgl-q-qdd\" or \"hermite-simpson\""};
  if (f.stance_constraint != "auto" && f.stance_constraint != "position" &&
      f.stance_constraint != "acceleration")
    throw Bad{w + ".stance_constraint must be \"auto\", \"position\" or \"acceleration\""};
  if (!(f.step_time_min > 0)) throw Bad{w + ".step_time_range must be positive"};
  if (f.step_time_max > 5) throw Bad{w + ".step_time_range above 5 s is not a walking step"};
  if (!(f.clearance_m >= 0 && f.clearance_m < 0.5)) throw Bad{w + ".clearance_m must be in [0, 0.5)"};
  if (!(f.friction_mu > 0 && f.friction_mu <= 2)) throw Bad{w + ".friction_mu must be in (0, 2]"};
  if (!(f.torso_pitch_max > 0 && f.torso_pitch_max < 1.5))
    throw Bad{w + ".torso_pitch_max must be in (0, 1.5)"};
  if (!(f.torso_roll_yaw_max > 0 && f.torso_roll_yaw_max < 1.5))
    throw Bad{w + ".torso_roll_yaw_max must be in (0, 1.5)"};
  if (!(f.start_stance_tol_m > 0 && f.start_stance_tol_m <= 1))
    throw Bad{w + ".start_stance_tol_m must be in (0, 1]"};
  if (!(f.torso_z_range[0] > 0)) throw Bad{w + ".torso_z_range must be above the ground"};
  if (!(f.impact_force_max > 0)) throw Bad{w + ".impact_force_max must be positive"};
  if (!(f.stance_force_max > 0)) throw Bad{w + ".stance_force_max must be positive"};
  if (f.objective != "energy" && f.objective != "speed_mse")
    throw Bad{w + ".objective must be \"energy\" or \"speed_mse\""};
  if (f.periodicity && f.steps < 3) throw Bad{w + ".periodicity needs at least 3 steps"};
  if (f.mirror_steps && f.steps < 3) throw Bad{w + ".mirror_steps needs at least 3 steps"};
  if (f.regularizer != "torque" && f.regularizer != "torque_rate" &&
      f.regularizer != "joint_acceleration")
    throw Bad{w + ".regularizer must be \"torque\", \"torque_rate\" or \"joint_acceleration\""};
  if (!(f.regularizer_weight >= 0 && f.regularizer_weight <= 1))
    throw Bad{w + ".regularizer_weight must be in [0, 1]"};
  if (f.energy_form != "deviation" && f.energy_form != "rate" && f.energy_form != "joint_power")
    throw Bad{w + ".energy_form must be \"deviation\", \"rate\" or \"joint_power\""};
  if (!(f.energy_weight > 0 && f.energy_weight <= 1e3))
    throw Bad{w + ".energy_weight must be in (0, 1000]"};
  if (!(f.cop_margin_m >= 0 && f.cop_margin_m < 0.03))
    throw Bad{w + ".cop_margin_m must be in [0, 0.03) (the sole is 6 cm wide)"};
  if (!(f.knee_min_rad >= 0 && f.knee_min_rad < 1.5))
    throw Bad{w + ".knee_min_rad must be in [0, 1.5)"};
  if (!(f.hip_yaw_max_rad >= 0 && f.hip_yaw_max_rad < 1.5))
    throw Bad{w + ".hip_yaw_max_rad must be in [0, 1.5) (0: the model's range)"};
  if (!(f.yaw_moment_max_m >= 0 && f.yaw_moment_max_m < 0.1))
    throw Bad{w + ".yaw_moment_max_m must be in [0, 0.1) (0: unbounded; the sole's corners are 5.2 cm out)"};
}

// fs::exists(p) throws on errors other than "not found" (a name too long, a loop of
// links); a config naming such a path is bad input, not a crash.
bool file_exists(const std::string& p) {
  std::error_code ec;
  const bool there = fs::exists(p, ec);
  return there && !ec;
}

std::string resolve(const std::string& p, const std::string& base) {
  fs::path q(p);
  if (q.is_relative()) q = fs::path(base) / q;
  return q.lexically_normal().string();
}

void parse_all(const json& j, const std::string& base, Config* c) {
  only_keys(j, kConfigKeys, "config");
  if (!j.contains("model")) throw Bad{"config: missing key 'model'"};
  get(j, "model", &c->model, "config");
  c->model = resolve(c->model, base);
  if (!file_exists(c->model)) throw Bad{"model file not found: " + c->model};
  c->sim_model = (fs::path(c->model).parent_path() / "cosmos.xml").string();
  if (j.contains("sim_model")) {
    get(j, "sim_model", &c->sim_model, "config");
    c->sim_model = resolve(c->sim_model, base);
  }
  if (!file_exists(c->sim_model)) throw Bad{"sim_model file not found: " + c->sim_model};
  get(j, "header_out", &c->header_out, "config");
  if (!c->header_out.empty()) c->header_out = resolve(c->header_out, base);
  get(j, "hessian", &c->hessian, "config");
  if (c->hessian != "limited-memory" && c->hessian != "exact")
    throw Bad{"config.hessian must be \"limited-memory\" or \"exact\""};
  get(j, "max_iter", &c->max_iter, "config");
  if (c->max_iter < 0) throw Bad{"config.max_iter must be >= 0"};
  get(j, "tol", &c->tol, "config");
  if (!(c->tol > 0)) throw Bad{"config.tol must be positive"};
  get(j, "lbfgs_memory", &c->lbfgs_memory, "config");
  if (c->lbfgs_memory < 1 || c->lbfgs_memory > 200) throw Bad{"config.lbfgs_memory must be in 1..200"};
  get(j, "mu_strategy", &c->mu_strategy, "config");
  if (c->mu_strategy != "adaptive" && c->mu_strategy != "monotone")
    throw Bad{"config.mu_strategy must be \"adaptive\" or \"monotone\""};
  get(j, "max_cpu_time_s", &c->max_cpu_time_s, "config");
  if (!(c->max_cpu_time_s > 0)) throw Bad{"config.max_cpu_time_s must be positive"};
  get(j, "timing_statistics", &c->timing_statistics, "config");
  get(j, "print_level", &c->print_level, "config");
  get(j, "accuracy_check", &c->accuracy_check, "config");
  get(j, "evaluate_only", &c->evaluate_only, "config");
  get(j, "threads", &c->threads, "config");
  if (c->threads < 1 || c->threads > 64) throw Bad{"config.threads must be in 1..64"};
  if (j.contains("ipopt_options")) {
    const json& o = j["ipopt_options"];
    if (!o.is_object()) throw Bad{"config.ipopt_options must be an object of option: value"};
    for (const auto& [name, v] : o.items()) {
      if (v.is_string()) c->ipopt_options.push_back({name, v.get<std::string>()});
      else if (v.is_number_integer()) c->ipopt_options.push_back({name, v.dump()});  // exact digits
      else if (v.is_number()) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", v.get<double>());
        c->ipopt_options.push_back({name, buf});
      } else {
        throw Bad{"config.ipopt_options." + name + " must be a string or a number"};
      }
    }
  }
  FormulationOptions base_f;
  if (j.contains("formulation")) {
    only_keys(j["formulation"], kFormKeys, "config.formulation");
    parse_form(j["formulation"], &base_f, "config.formulation");
  }
  if (!j.contains("gaits") || !j["gaits"].is_array() || j["gaits"].empty())
    throw Bad{"config: 'gaits' must be a non-empty array"};
  std::set<std::string> names;
  for (size_t i = 0; i < j["gaits"].size(); ++i) {
    const json& g = j["gaits"][i];
    const std::string w = "config.gaits[" + std::to_string(i) + "]";
    std::set<std::string> keys = kFormKeys;
    keys.insert(kGaitOnlyKeys.begin(), kGaitOnlyKeys.end());
    only_keys(g, keys, w);
    GaitSpec s;
    s.f = base_f;
    parse_form(g, &s.f, w);
    check_form(s.f, w);
    if (!g.contains("speed_mps")) throw Bad{w + ": missing key 'speed_mps'"};
    get(g, "speed_mps", &s.speed_mps, w);
    if (!(s.speed_mps >= 0 && s.speed_mps <= 1.5))
      throw Bad{w + ".speed_mps " + std::to_string(s.speed_mps) + " out of range [0, 1.5]"};
    get(g, "slope_deg", &s.slope_deg, w);
    if (!(std::abs(s.slope_deg) <= 15)) throw Bad{w + ".slope_deg out of range [-15, 15]"};
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s_%.2f", s.slope_deg == 0 ? "level" : "slope", s.speed_mps);
    s.name = buf;
    get(g, "name", &s.name, w);
    if (s.name.empty() || !names.insert(s.name).second)
      throw Bad{w + ".name '" + s.name + "' is empty or not unique"};
    // The name is a file name in the output folder (<name>.json): no folders, no dot files.
    if (s.name.size() > 100 || s.name[0] == '.' ||
        s.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                 "0123456789._-") != std::string::npos)
      throw Bad{w + ".name must be 1-100 of A-Z a-z 0-9 . _ - and not start with '.'"};
    get(g, "export", &s.export_gait, w);
    get(g, "warm_start", &s.warm_start, w);
    get(g, "warm_start_from", &s.warm_start_from, w);
    if (!s.warm_start_from.empty()) {
      s.warm_start_from = resolve(s.warm_start_from, base);
      if (!file_exists(s.warm_start_from))
        throw Bad{w + ".warm_start_from: file not found: " + s.warm_start_from};
    }
    if (s.warm_start != "previous" && s.warm_start != "none" &&
        (s.warm_start == s.name || !names.count(s.warm_start)))
      throw Bad{w + ".warm_start must be \"previous\", \"none\" or the name of an earlier gait"};
    c->gaits.push_back(s);
  }
}

}  // namespace

namespace {
// Errors quote the input (key names, paths): control characters would break the one line.
std::string one_line(std::string m) {
  for (char& ch : m)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';
  return m;
}
}  // namespace

std::string config_keys_json() {
  std::set<std::string> gait = kFormKeys;
  gait.insert(kGaitOnlyKeys.begin(), kGaitOnlyKeys.end());
  return json({{"config", kConfigKeys}, {"formulation", kFormKeys}, {"gait", gait}}).dump();
}

bool parse_config(const std::string& text, const std::string& base_dir, Config* cfg,
                  std::string* err) {
  *cfg = Config{};
  cfg->text = text;
  try {
    const json j = json::parse(text);
    parse_all(j, base_dir, cfg);
  } catch (const Bad& b) {
    *err = one_line(b.msg);
    return false;
  } catch (const json::exception& e) {
    std::string m = e.what();
    *err = one_line("config is not valid JSON: " + m.substr(0, m.find('\n')));
    return false;
  }
  return true;
}

bool load_config(const std::string& path, Config* cfg, std::string* err) {
  std::ifstream in(path);
  if (!in) {
    *err = "cannot read config file " + path;
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string base = fs::path(path).parent_path().string();
  if (!parse_config(ss.str(), base.empty() ? "." : base, cfg, err)) {
    *err = path + ": " + *err;
    return false;
  }
  cfg->path = path;
  return true;
}

}  // namespace cosmos::opt
