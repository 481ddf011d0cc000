// load_robot (robot.hpp): the model through MuJoCo, and the numbers of RobotExtras from
// its sole geom and custom numerics.
#include <mujoco/mujoco.h>

#include "robot.hpp"

namespace cosmos::opt {
namespace {

bool numeric(const mjModel* mm, const char* name, int n, double* out, std::string* err) {
  const int id = mj_name2id(mm, mjOBJ_NUMERIC, name);
  if (id < 0 || mm->numeric_size[id] != n) {
    *err = std::string("model lacks custom numeric '") + name + "' of size " + std::to_string(n);
    return false;
  }
  for (int i = 0; i < n; ++i) out[i] = mm->numeric_data[mm->numeric_adr[id] + i];
  return true;
}

}  // namespace

bool load_robot(const std::string& mjcf, dyn::RobotModel* m, RobotExtras* ex, std::string* err) {
  char buf[1000] = "";
  mjModel* mm = mj_loadXML(mjcf.c_str(), nullptr, buf, sizeof buf);
  if (!mm) {
    *err = "cannot load model " + mjcf + ": " + buf;
    return false;
  }
  bool ok = dyn::RobotModel::from_mujoco(mm, m, err);
  if (ok) {
    const int g = mj_name2id(mm, mjOBJ_GEOM, "l_sole");
    if (g < 0 || mm->geom_type[g] != mjGEOM_BOX) {
      *err = "model lacks the box geom 'l_sole'";
      ok = false;
    } else {
      ex->sole_half_length = mm->geom_size[3 * g + 0];
      ex->sole_half_width = mm->geom_size[3 * g + 1];
    }
  }
  ok = ok && numeric(mm, "cosmos_qvel_max", 1, &ex->qvel_max, err) &&
       numeric(mm, "cosmos_torque_max", 1, &ex->torque_max, err) &&
       numeric(mm, "cosmos_stand_sagittal", 3, ex->stand.data(), err);
  mj_deleteModel(mm);
  return ok;
}

}  // namespace cosmos::opt
