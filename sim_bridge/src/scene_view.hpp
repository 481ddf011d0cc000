// The MuJoCo scene, camera, options and render context that the headless renderer and the
// replay window both draw with: allocated once per model, the model's "track" camera if it
// has one (else MuJoCo's free camera).
#pragma once

#include <mujoco/mujoco.h>

namespace simb {

// Needs a current OpenGL context (EGL or a window).
inline void scene_view_make(const mjModel* m, mjvScene* scn, mjvCamera* cam, mjvOption* opt,
                            mjrContext* con) {
  mjv_defaultScene(scn);
  mjv_defaultCamera(cam);
  mjv_defaultOption(opt);
  mjr_defaultContext(con);
  mjv_makeScene(m, scn, 2000);
  mjr_makeContext(m, con, mjFONTSCALE_100);
  const int track = mj_name2id(m, mjOBJ_CAMERA, "track");
  if (track >= 0) {
    cam->type = mjCAMERA_FIXED;
    cam->fixedcamid = track;
  }
}

inline void scene_view_free(mjvScene* scn, mjrContext* con) {
  mjr_freeContext(con);
  mjv_freeScene(scn);
}

}  // namespace simb
