// cosmos::write_gaitlib_header and cosmos::model_hash (contract: gaitlib_writer.hpp).
#include "gaitlib_writer.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "atomic_write.hpp"
#include "sha256.hpp"

namespace cosmos {
namespace {

constexpr int kNJ = 10, kNBody = 11, kNPhase = 51;  // = rtc_gaitlib_types.h

bool read_file(const std::string& path, std::string* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream ss;
  ss << f.rdbuf();
  *out = ss.str();
  return true;
}

std::string dir_of(const std::string& path) {
  size_t k = path.find_last_of('/');
  return k == std::string::npos ? std::string(".") : path.substr(0, k);
}

// Depth first, each file before the files it includes, in order of appearance. The
// CMake check (gaitlib/check_model_hash.cmake) walks the same order.
bool concat_with_includes(const std::string& path, std::string* all, int depth) {
  std::string text;
  if (depth > 8 || !read_file(path, &text)) return false;
  *all += text;
  static const std::regex inc("<include file=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), inc);
       it != std::sregex_iterator(); ++it)
    if (!concat_with_includes(dir_of(path) + "/" + (*it)[1].str(), all, depth + 1)) return false;
  return true;
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string arr(const double* v, int n) {
  std::string s = "{";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "}";
}

std::string cstr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if ((unsigned char)c < 32) o += ' ';
    else o += c;
  }
  return o + "\"";
}

// Actuated joint index (actuator order = docs/CONVENTIONS.md order) of MuJoCo joint j.
int actuated_index(const mjModel* m, int j) {
  for (int a = 0; a < m->nu; ++a)
    if (m->actuator_trnid[2 * a] == j) return a;
  return -1;
}

std::string site(const mjModel* m, const char* name, std::string* err) {
  int s = mj_name2id(m, mjOBJ_SITE, name);
  if (s < 0) {
    *err = std::string("model has no site '") + name + "'";
    return "{0}";
  }
  return "{" + std::to_string(m->site_bodyid[s] - 1) + ", " + arr(m->site_pos + 3 * s, 3) +
         ", " + arr(m->site_quat + 4 * s, 4) + "}";
}

std::string body_entry(const mjModel* m, int b, std::string* err) {
  int j = m->body_jntnum[b] == 1 ? m->body_jntadr[b] : -1;
  int jidx = -1;
  double axis[3] = {0, 0, 0}, jpos[3] = {0, 0, 0};
  if (j >= 0 && m->jnt_type[j] == mjJNT_HINGE) {
    jidx = actuated_index(m, j);
    if (jidx < 0) *err = "hinge without an actuator";
    std::copy(m->jnt_axis + 3 * j, m->jnt_axis + 3 * j + 3, axis);
    std::copy(m->jnt_pos + 3 * j, m->jnt_pos + 3 * j + 3, jpos);
  } else if (b != 1) {
    *err = "body " + std::to_string(b) + " is not a single-hinge body";
  }
  std::ostringstream o;
  o << "    {" << m->body_parentid[b] - 1 << ", " << jidx << ", " << arr(m->body_pos + 3 * b, 3)
    << ", " << arr(m->body_quat + 4 * b, 4) << ",\n     " << arr(axis, 3) << ", " << arr(jpos, 3)
    << ", " << num(m->body_mass[b]) << ", " << arr(m->body_ipos + 3 * b, 3) << ",\n     "
    << arr(m->body_iquat + 4 * b, 4) << ", " << arr(m->body_inertia + 3 * b, 3) << "}";
  return o.str();
}

double custom_numeric(const mjModel* m, const char* name, int k, double dflt) {
  int id = mj_name2id(m, mjOBJ_NUMERIC, name);
  if (id < 0 || k >= m->numeric_size[id]) return dflt;
  return m->numeric_data[m->numeric_adr[id] + k];
}

std::string robot_params(const mjModel* m, std::string* err) {
  if (m->nbody != kNBody + 1 || m->nu != kNJ) {
    *err = "model must have 11 bodies below the world and 10 actuators";
    return "";
  }
  std::ostringstream o;
  o << "static const rtc_robot_params rtc_gaitlib_robot = {\n  {\n";
  for (int b = 1; b <= kNBody; ++b) o << body_entry(m, b, err) << (b < kNBody ? ",\n" : "\n");
  double jb[kNJ], lo[kNJ], hi[kNJ], arm[kNJ];
  for (int a = 0; a < kNJ; ++a) {
    int j = m->actuator_trnid[2 * a];
    jb[a] = m->jnt_bodyid[j] - 1;
    lo[a] = m->jnt_range[2 * j];
    hi[a] = m->jnt_range[2 * j + 1];
    arm[a] = m->dof_armature[m->jnt_dofadr[j]];
  }
  o << "  },\n  {";
  for (int a = 0; a < kNJ; ++a) o << (a ? ", " : "") << (int)jb[a];
  double stand[3];
  for (int k = 0; k < 3; ++k) stand[k] = custom_numeric(m, "cosmos_stand_sagittal", k, 0);
  o << "},\n  " << arr(lo, kNJ) << ",\n  " << arr(hi, kNJ) << ",\n  " << arr(arm, kNJ) << ",\n  "
    << num(custom_numeric(m, "cosmos_torque_max", 0, m->actuator_ctrlrange[1])) << ", "
    << num(custom_numeric(m, "cosmos_qvel_max", 0, 1e9)) << ", " << num(mj_getTotalmass(m))
    << ", " << arr(stand, 3) << ", " << num(-m->opt.gravity[2]) << ",\n  "
    << site(m, "imu", err) << ",\n  {" << site(m, "l_ankle_ft", err) << ", "
    << site(m, "r_ankle_ft", err) << "},\n  {" << site(m, "l_sole", err) << ", "
    << site(m, "r_sole", err) << "}\n};\n";
  return o.str();
}

// Linear resampling of n uniform phase samples to kNPhase.
double sample(const std::vector<double>& v, int k) {
  double x = (double)k / (kNPhase - 1) * (double)(v.size() - 1);
  size_t i = std::min((size_t)x, v.size() - 2);
  double f = x - (double)i;
  return v[i] * (1 - f) + v[i + 1] * f;
}

std::string series(const std::vector<double>& v) {
  double out[kNPhase];
  for (int k = 0; k < kNPhase; ++k) out[k] = sample(v, k);
  return arr(out, kNPhase);
}

std::string joint_series(const std::vector<std::array<double, 10>>& v) {
  std::string s = "{";
  for (int k = 0; k < kNPhase; ++k) {
    double row[kNJ];
    for (int j = 0; j < kNJ; ++j) {
      std::vector<double> col(v.size());
      for (size_t i = 0; i < v.size(); ++i) col[i] = v[i][j];
      row[j] = sample(col, k);
    }
    s += (k ? ",\n      " : "") + arr(row, kNJ);
  }
  return s + "}";
}

std::string check_gait(const GaitData& g) {
  size_t n = g.body_x.size();
  const std::vector<const std::vector<double>*> all = {&g.body_x,  &g.body_z,  &g.body_pitch,
                                                       &g.swing_x, &g.swing_z, &g.swing_pitch,
                                                       &g.com_x,   &g.com_z,
                                                       &g.swing_y, &g.com_y};
  if (n < 2) return "gait '" + g.name + "' has fewer than 2 samples";
  for (auto* v : all)
    if (v->size() != n) return "gait '" + g.name + "': trajectories differ in length";
  if (g.q.size() != n || g.qd.size() != n || g.tau.size() != n)
    return "gait '" + g.name + "': joint trajectories differ in length";
  if (!(g.step_time_s > 0)) return "gait '" + g.name + "': step_time_s must be > 0";
  for (auto* v : all)
    for (double x : *v)
      if (!std::isfinite(x)) return "gait '" + g.name + "': non-finite sample";
  return "";
}

std::string gait_entry(const GaitData& g) {
  std::ostringstream o;
  o << "  { /* " << g.name << " */\n    " << num(g.target_speed_mps) << ", "
    << num(g.achieved_speed_mps) << ", " << num(g.slope_deg * M_PI / 180.0) << ", "
    << num(g.step_time_s) << ",\n    " << series(g.body_x) << ",\n    " << series(g.body_z)
    << ",\n    " << series(g.body_pitch) << ",\n    " << series(g.swing_x) << ",\n    "
    << series(g.swing_z) << ",\n    " << series(g.swing_pitch) << ",\n    " << series(g.com_x)
    << ",\n    " << series(g.com_z) << ",\n    " << series(g.swing_y) << ",\n    "
    << series(g.com_y) << ",\n    " << joint_series(g.q) << ",\n    "
    << joint_series(g.qd) << ",\n    " << joint_series(g.tau) << "\n  }";
  return o.str();
}

std::string provenance_entry(const GaitData& g) {
  double e[4] = {0, 0, 0, 0};
  int n = (int)std::min<size_t>(4, g.energy_change_per_step_j.size());
  for (int i = 0; i < n; ++i) e[i] = g.energy_change_per_step_j[i];
  return "  {" + cstr(g.name) + ", " + cstr(g.status) + ", " + std::to_string(g.iterations) +
         ", " + num(g.max_constraint_violation) + ", " + arr(e, 4) + ", " + std::to_string(n) +
         "}";
}

std::string header_text(const std::string& robot, const Provenance& p,
                        const std::vector<GaitData>& gaits) {
  std::ostringstream o;
  const std::string regen = p.regenerate.empty() ? "see gaitlib/README.md" : p.regenerate;
  o << "/* GENERATED by cosmos::write_gaitlib_header (gaitlib/writer). Do not edit.\n"
       " * Regenerate: " << regen << " */\n"
       "#ifndef COSMOS_GAITLIB_H\n#define COSMOS_GAITLIB_H\n#include \"rtc_gaitlib_types.h\"\n\n"
    << "#define RTC_GAITLIB_MODEL_HASH " << cstr(p.model_hash) << "\n"
    << "#define RTC_GAITLIB_GENERATOR " << cstr(p.generator) << "\n"
    << "#define RTC_GAITLIB_OPTIONS_JSON " << cstr(p.options_json) << "\n"
    << "#define RTC_GAITLIB_IPOPT_VERSION " << cstr(p.ipopt_version) << "\n"
    << "#define RTC_GAITLIB_CREATED_UTC " << cstr(p.created_utc) << "\n"
    << "#define RTC_GAIT_COUNT " << gaits.size() << "\n\n"
    << robot << "\nstatic const rtc_gait rtc_gaitlib_gaits[RTC_GAIT_COUNT] = {\n";
  for (size_t i = 0; i < gaits.size(); ++i) o << gait_entry(gaits[i]) << (i + 1 < gaits.size() ? ",\n" : "\n");
  o << "};\n\nstatic const rtc_gait_provenance rtc_gaitlib_provenance[RTC_GAIT_COUNT] = {\n";
  for (size_t i = 0; i < gaits.size(); ++i)
    o << provenance_entry(gaits[i]) << (i + 1 < gaits.size() ? ",\n" : "\n");
  o << "};\n\n#endif\n";
  return o.str();
}

}  // namespace

std::string model_hash(const std::string& cosmos_xml_path) {
  std::string all;
  if (!concat_with_includes(cosmos_xml_path, &all, 0)) return "";
  return sha256_hex(all);
}

std::string write_gaitlib_header(const mjModel_* m, const Provenance& prov,
                                 const std::vector<GaitData>& gaits_in, const std::string& path) {
  if (!m) return "write_gaitlib_header: no model";
  if (gaits_in.empty()) return "write_gaitlib_header: no gaits";
  if (prov.model_hash.size() != 64) return "write_gaitlib_header: provenance needs the model hash";
  for (const auto& g : gaits_in) {
    std::string e = check_gait(g);
    if (!e.empty()) return "write_gaitlib_header: " + e;
  }
  // The controller interpolates between neighbours: order by slope, then speed.
  std::vector<GaitData> gaits = gaits_in;
  std::stable_sort(gaits.begin(), gaits.end(), [](const GaitData& a, const GaitData& b) {
    return a.slope_deg != b.slope_deg ? a.slope_deg < b.slope_deg
                                      : a.target_speed_mps < b.target_speed_mps;
  });
  std::string err;
  std::string robot = robot_params(m, &err);
  if (!err.empty()) return "write_gaitlib_header: " + err;
  err = write_file_atomic(path, header_text(robot, prov, gaits));
  return err.empty() ? "" : "write_gaitlib_header: " + err;
}

}  // namespace cosmos
