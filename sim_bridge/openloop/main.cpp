// openloop_replay: plays an optimised step open loop in MuJoCo from the optimiser's node-0
// state with its torques and prints how fast the two diverge (README.md next to this file).
#include "openloop.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>

namespace ol = cosmos::openloop;

namespace {

const char* const kUsage =
    "usage: openloop_replay SOLUTION.json [options]\n"
    "Replays the optimiser's step open loop in MuJoCo (from its node-0 state, with its\n"
    "torques) and prints the errors against the optimiser's trajectory over time.\n"
    "  --model PATH        simulator model (default models/cosmos.xml, free joint)\n"
    "  --opt-model PATH    reference model, slide+hinge torso (default models/cosmos_opt.xml)\n"
    "  --step S            start from node 0 of step S (default 0)\n"
    "  --beyond N          replay N steps past the first (default 1)\n"
    "  --every DT          print a row every DT s (default 0.01)\n"
    "  --torque lagrange|linear|zoh   torque interpolation between nodes (default lagrange)\n"
    "  --timestep DT       override opt.timestep (model: 0.0005)\n"
    "  --integrator euler|rk4\n"
    "  --cone pyramidal|elliptic\n"
    "  --impratio X\n"
    "  --noslip N          noslip iterations\n"
    "  --solref TC,DR      solref of every geom (MuJoCo default 0.02,1)\n"
    "  --solimp D0,DW,W    solimp of every geom (MuJoCo default 0.9,0.95,0.001)\n"
    "  --friction MU       sliding friction of every geom\n"
    "  --armature A        armature of every leg joint (the optimiser uses the model's)\n"
    "  --damping B         damping of every leg joint\n"
    "  --sole-scale K      sole boxes K times longer and wider (the optimiser's CoP bound\n"
    "                      then lies inside MuJoCo's sole)\n"
    "  --wrench            contact off; the optimiser's stance wrench pushes the stance foot\n"
    "  --summary           print only the summary line\n"
    "Exit: 0 done, 2 bad input.\n";

bool parse_list(const char* s, std::vector<double>* v) {
  std::stringstream ss(s);
  std::string item;
  v->clear();
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end) return false;
    v->push_back(x);
  }
  return !v->empty();
}

bool parse_num(const char* s, double* x) {
  char* end = nullptr;
  *x = std::strtod(s, &end);
  return *s && !*end && std::isfinite(*x);
}

int bad(const std::string& msg) {
  std::fprintf(stderr, "openloop_replay: %s\n", msg.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  ol::Options o;
  o.sim_model = std::string(COSMOS_MODEL_DIR) + "/cosmos.xml";
  o.opt_model = std::string(COSMOS_MODEL_DIR) + "/cosmos_opt.xml";
  std::string path;
  bool summary_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--summary") {
      summary_only = true;
      continue;
    }
    if (a == "--wrench") {
      o.wrench = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) {
      if (!path.empty()) return bad("more than one solution file given");
      path = a;
      continue;
    }
    if (i + 1 >= argc) return bad(a + " needs a value");
    const char* v = argv[++i];
    double x = 0;
    std::vector<double> l;
    if (a == "--model") {
      o.sim_model = v;
    } else if (a == "--opt-model") {
      o.opt_model = v;
    } else if (a == "--step" && parse_num(v, &x) && x >= 0 && x == std::floor(x)) {
      o.start_step = int(x);
    } else if (a == "--beyond" && parse_num(v, &x) && x >= 0 && x == std::floor(x)) {
      o.steps_beyond = int(x);
    } else if (a == "--every" && parse_num(v, &x) && x > 0) {
      o.print_every = x;
    } else if (a == "--torque" && (!std::strcmp(v, "lagrange") || !std::strcmp(v, "linear") || !std::strcmp(v, "zoh"))) {
      o.torque = !std::strcmp(v, "lagrange") ? ol::Interp::kLagrange
                 : !std::strcmp(v, "linear") ? ol::Interp::kLinear
                                             : ol::Interp::kZoh;
    } else if (a == "--timestep" && parse_num(v, &x) && x > 0 && x < 0.1) {
      o.timestep = x;
    } else if (a == "--integrator" && (!std::strcmp(v, "euler") || !std::strcmp(v, "rk4"))) {
      o.integrator = !std::strcmp(v, "euler") ? mjINT_EULER : mjINT_RK4;
    } else if (a == "--cone" && (!std::strcmp(v, "pyramidal") || !std::strcmp(v, "elliptic"))) {
      o.cone = !std::strcmp(v, "pyramidal") ? mjCONE_PYRAMIDAL : mjCONE_ELLIPTIC;
    } else if (a == "--impratio" && parse_num(v, &x) && x >= 1) {
      o.impratio = x;
    } else if (a == "--noslip" && parse_num(v, &x) && x >= 0 && x == std::floor(x)) {
      o.noslip = int(x);
    } else if (a == "--solref" && parse_list(v, &l) && l.size() == 2) {
      o.solref = l;
    } else if (a == "--solimp" && parse_list(v, &l) && l.size() == 3) {
      o.solimp = l;
    } else if (a == "--friction" && parse_num(v, &x) && x >= 0) {
      o.friction = x;
    } else if (a == "--armature" && parse_num(v, &x) && x >= 0) {
      o.armature = x;
    } else if (a == "--sole-scale" && parse_num(v, &x) && x > 0.1 && x < 10) {
      o.sole_scale = x;
    } else if (a == "--damping" && parse_num(v, &x) && x >= 0) {
      o.damping = x;
    } else {
      return bad("bad option or value: " + a + " " + v + " (see --help)");
    }
  }
  if (path.empty()) return bad("no solution file given (see --help)");

  ol::Solution sol;
  ol::Result r;
  std::string err;
  if (!ol::load_solution(path, &sol, &err)) return bad(err);
  if (!ol::replay(sol, o, &r, &err)) return bad(err);

  const double deg = 180 / M_PI;
  if (r.t0_stance_tilt > 0.5 / deg)  // the simulator's floor is level
    std::fprintf(stderr, "openloop_replay: warning: the stance sole is %.1f deg from level at t=0: "
                 "a slope gait, replayed on MuJoCo's level floor\n", r.t0_stance_tilt * deg);
  if (!summary_only) {
    std::printf("# %s, from node 0 of step %d (%s stance), step %.4f s, %d MuJoCo steps\n",
                sol.name.c_str(), o.start_step, sol.steps[o.start_step].left_stance ? "left" : "right",
                r.step_end_t, r.sim_steps);
    std::printf("# t=0 mapping: CoG %.3g m, stance sole %.3g m, swing sole %.3g m, CoG velocity %.3g m/s, "
                "swing sole velocity %.3g m/s from the optimiser's\n",
                r.t0_com_err, r.t0_stance_err, r.t0_swing_err, r.t0_vcom_err, r.t0_swing_vel_err);
    std::printf("%7s %4s %8s %7s %7s %7s %8s %8s %8s %8s %8s %8s %7s %7s\n", "t_ms", "step", "dCoG_mm",
                "dx_mm", "dy_mm", "dz_mm", "pitch_d", "qrms_d", "slip_mm", "sink_mm", "rot_d", "swdz_mm",
                "Fz_sim", "Fz_opt");
    for (const ol::Row& w : r.rows)
      std::printf("%7.1f %4d %8.2f %7.2f %7.2f %7.2f %8.3f %8.3f %8.2f %8.2f %8.3f %8.2f %7.0f %7.0f\n",
                  w.t * 1e3, w.step, w.com_err * 1e3, w.com_dx * 1e3, w.com_dy * 1e3, w.com_dz * 1e3,
                  w.pitch_err * deg, w.q_rms * deg, w.slip * 1e3, w.sink * 1e3, w.rot * deg,
                  w.swing_dz * 1e3, w.fz_sim, w.fz_opt);
  }
  const ol::Row& e = r.at_step_end;
  const ol::Row& z = r.rows.back();
  auto ms = [](double t) { return t < 0 ? std::string("never") : std::to_string(int(std::lround(t * 1e3))) + "ms"; };
  std::printf("summary: %s step %d: CoG err 1cm at %s, 5cm at %s; at step end (%.0f ms) CoG %.1f mm, "
              "pitch %.2f deg, q rms %.2f deg, slip %.1f mm, foot rot %.2f deg, swing dz %.1f mm; at %.0f ms CoG %.1f mm\n",
              sol.name.c_str(), o.start_step, ms(r.t_1cm).c_str(), ms(r.t_5cm).c_str(),
              r.step_end_t * 1e3, e.com_err * 1e3, e.pitch_err * deg, e.q_rms * deg, e.slip * 1e3, e.rot * deg,
              e.swing_dz * 1e3, z.t * 1e3, z.com_err * 1e3);
  return 0;
}
