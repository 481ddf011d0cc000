// pd_hold: answers every STATE with a joint PD command holding the model's "stand"
// keyframe pose (ankles pitched by -slope, as sim_bridge --slope places the robot).
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "commander.hpp"
#include "cosmos_joints.hpp"

#ifndef COSMOS_DEFAULT_MODEL
#define COSMOS_DEFAULT_MODEL "models/cosmos.xml"
#endif

namespace {

struct Hold {
  double q[simb::kNJ];
  double kp, kd;
};

void hold_cmd(const cosmos_robot_state_t&, cosmos_joint_cmd_t* c, void* user) {
  const Hold* h = static_cast<const Hold*>(user);
  for (int j = 0; j < simb::kNJ; ++j) {
    c->q_des[j] = h->q[j];
    c->kp[j] = h->kp;
    c->kd[j] = h->kd;
  }
}

// Reads the stand keyframe's joint angles from the model.
std::string load_stand(const std::string& path, double slope_rad, Hold* h) {
  char err[500] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  if (!m) {
    for (char& c : err) c = c == '\n' ? ' ' : c;  // one line on stderr
    return "cannot load model '" + path + "': " + err;
  }
  int key = mj_name2id(m, mjOBJ_KEY, "stand");
  std::string e;
  for (int j = 0; j < simb::kNJ && key >= 0; ++j) {
    int jid = mj_name2id(m, mjOBJ_JOINT, simb::kJointNames[j]);
    if (jid < 0) { e = std::string("model lacks joint ") + simb::kJointNames[j]; break; }
    h->q[j] = m->key_qpos[key * m->nq + m->jnt_qposadr[jid]];
  }
  if (key < 0) e = "model lacks keyframe 'stand'";
  mj_deleteModel(m);
  for (int a : simb::kAnkle) h->q[a] -= slope_rad;
  return e;
}

bool num(const char* s, double* v) {
  char* end = nullptr;
  *v = std::strtod(s, &end);
  return end != s && !*end && std::isfinite(*v);
}

}  // namespace

int main(int argc, char** argv) {
  simb::CommanderOptions co;
  int rc_argc = 0;
  char** rest = new char*[argc + 1];
  std::string err = simb::parse_commander_options(argc, argv, &co, &rc_argc, rest);
  Hold h{};
  // kp 300 lets the joints sag under gravity until the CoP reaches the heel and the robot
  // tips back; 800 holds the torso within ~2 mm of the keyframe height.
  h.kp = 800;
  h.kd = 10;
  double slope_deg = 0;
  std::string model = COSMOS_DEFAULT_MODEL;
  for (int i = 1; i < rc_argc && err.empty(); ++i) {
    const char* a = rest[i];
    const char* v = i + 1 < rc_argc ? rest[i + 1] : nullptr;
    bool ok = v != nullptr;
    if (!std::strcmp(a, "--help")) {
      std::puts("usage: pd_hold [--model F] [--kp KP] [--kd KD] [--slope DEG] [--lcm-url U]\n"
                "               [--prefix P] [--idle-exit-ms N]");
      return 0;
    } else if (ok && !std::strcmp(a, "--model")) model = v;
    else if (ok && !std::strcmp(a, "--kp")) ok = num(v, &h.kp) && h.kp >= 0;
    else if (ok && !std::strcmp(a, "--kd")) ok = num(v, &h.kd) && h.kd >= 0;
    else if (ok && !std::strcmp(a, "--slope")) ok = num(v, &slope_deg) && std::fabs(slope_deg) <= 30;
    else { err = std::string("unknown option or missing value: ") + a; break; }
    if (!ok) err = std::string("bad value for ") + a;
    ++i;
  }
  const int code = err.empty() ? 1 : 2;  // a bad command line is a usage error
  if (err.empty()) err = load_stand(model, slope_deg * M_PI / 180.0, &h);
  delete[] rest;
  if (!err.empty()) {
    std::fprintf(stderr, "pd_hold: %s\n", err.c_str());
    return code;
  }
  return simb::run_commander("pd_hold", co, hold_cmd, &h);
}
