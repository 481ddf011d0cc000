// Facts about the Cosmos model asserted from the loaded mjModel (paper Table I, issue 2).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <string>

namespace {

const char* const kJoints[10] = {"l_hip_roll", "l_hip_yaw", "l_hip_pitch", "l_knee",
                                 "l_ankle",    "r_hip_roll", "r_hip_yaw", "r_hip_pitch",
                                 "r_knee",     "r_ankle"};

class Model : public ::testing::Test {
 protected:
  static mjModel* load(const char* file) {
    char err[1000] = "";
    mjModel* m = mj_loadXML((std::string(COSMOS_MODEL_DIR) + "/" + file).c_str(), nullptr,
                            err, sizeof err);
    EXPECT_NE(m, nullptr) << err;
    return m;
  }
  void SetUp() override {
    m = load("cosmos.xml");
    ASSERT_NE(m, nullptr);
    d = mj_makeData(m);
  }
  void TearDown() override {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  mjModel* m = nullptr;
  mjData* d = nullptr;
};

}  // namespace

TEST_F(Model, HasAFreeBaseThenTheTenJointsInInterfaceOrder) {
  ASSERT_EQ(m->njnt, 11);
  EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
  EXPECT_EQ(m->nq, 17);
  EXPECT_EQ(m->nv, 16);
  for (int j = 0; j < 10; ++j) {
    EXPECT_STREQ(mj_id2name(m, mjOBJ_JOINT, j + 1), kJoints[j]);
    EXPECT_EQ(m->jnt_type[j + 1], mjJNT_HINGE);
    EXPECT_EQ(m->jnt_qposadr[j + 1], 7 + j);
    EXPECT_EQ(m->jnt_dofadr[j + 1], 6 + j);
  }
}

TEST_F(Model, JointAxesFollowTheConventions) {
  const double axes[5][3] = {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
  for (int j = 0; j < 10; ++j)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m->jnt_axis[3 * (j + 1) + k], axes[j % 5][k]) << j;
}

TEST_F(Model, ActuatorsAreTorqueMotorsLimitedTo200Nm) {
  ASSERT_EQ(m->nu, 10);
  for (int a = 0; a < 10; ++a) {
    EXPECT_STREQ(mj_id2name(m, mjOBJ_ACTUATOR, a), kJoints[a]);
    EXPECT_EQ(m->actuator_trnid[2 * a], a + 1);
    EXPECT_EQ(m->actuator_gear[6 * a], 1.0);
    EXPECT_TRUE(m->actuator_ctrllimited[a]);
    EXPECT_EQ(m->actuator_ctrlrange[2 * a], -200.0);
    EXPECT_EQ(m->actuator_ctrlrange[2 * a + 1], 200.0);
  }
}

TEST_F(Model, VelocityLimitIsThreePiAndArmatureIsPositive) {
  int id = mj_name2id(m, mjOBJ_NUMERIC, "cosmos_qvel_max");
  ASSERT_GE(id, 0);
  EXPECT_NEAR(m->numeric_data[m->numeric_adr[id]], 3 * M_PI, 1e-12);
  for (int j = 0; j < 10; ++j) EXPECT_GT(m->dof_armature[6 + j], 0.0) << kJoints[j];
}

TEST_F(Model, TotalMassIsAtMost30kg) {
  double total = 0;
  for (int b = 1; b < m->nbody; ++b) total += m->body_mass[b];
  EXPECT_LE(total, 30.0);
  EXPECT_GT(total, 20.0);  // a biped with an 18 kg torso, not an empty model
}

TEST_F(Model, FeetAre85mmLongWithFriction07AndTheFloorToo) {
  for (const char* sole : {"l_sole", "r_sole"}) {
    int g = mj_name2id(m, mjOBJ_GEOM, sole);
    ASSERT_GE(g, 0) << sole;
    EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
    EXPECT_NEAR(2 * m->geom_size[3 * g], 0.085, 1e-12);
    EXPECT_NEAR(m->geom_friction[3 * g], 0.7, 1e-12);
  }
  int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  EXPECT_EQ(m->geom_type[floor], mjGEOM_PLANE);
  EXPECT_NEAR(m->geom_friction[3 * floor], 0.7, 1e-12);
}

TEST_F(Model, HasTheSensorsOfARealCosmosAndTheGroundTruthOnes) {
  struct S { const char* name; int type; int dim; };
  const S want[] = {{"imu_quat", mjSENS_FRAMEQUAT, 4},    {"imu_gyro", mjSENS_GYRO, 3},
                    {"imu_accel", mjSENS_ACCELEROMETER, 3}, {"l_ankle_force", mjSENS_FORCE, 3},
                    {"l_ankle_torque", mjSENS_TORQUE, 3},  {"r_ankle_force", mjSENS_FORCE, 3},
                    {"r_ankle_torque", mjSENS_TORQUE, 3},  {"gt_com_pos", mjSENS_SUBTREECOM, 3},
                    {"gt_com_vel", mjSENS_SUBTREELINVEL, 3}, {"gt_torso_linvel", mjSENS_FRAMELINVEL, 3},
                    {"gt_torso_angvel", mjSENS_FRAMEANGVEL, 3}};
  for (const S& s : want) {
    int id = mj_name2id(m, mjOBJ_SENSOR, s.name);
    ASSERT_GE(id, 0) << s.name;
    EXPECT_EQ(m->sensor_type[id], s.type) << s.name;
    EXPECT_EQ(m->sensor_dim[id], s.dim) << s.name;
  }
  for (const char* kind : {"q_", "qd_", "tau_"}) {
    const int type = kind[1] == 'd' ? mjSENS_JOINTVEL
                     : kind[0] == 't' ? mjSENS_ACTUATORFRC : mjSENS_JOINTPOS;
    for (const char* j : kJoints) {
      int id = mj_name2id(m, mjOBJ_SENSOR, (std::string(kind) + j).c_str());
      ASSERT_GE(id, 0) << kind << j;
      EXPECT_EQ(m->sensor_type[id], type);
    }
  }
}

TEST_F(Model, StandKeyframePutsBothSolesOnTheGround) {
  int key = mj_name2id(m, mjOBJ_KEY, "stand");
  ASSERT_GE(key, 0);
  mj_resetDataKeyframe(m, d, key);
  mj_forward(m, d);
  for (const char* s : {"l_sole", "r_sole"}) {
    int id = mj_name2id(m, mjOBJ_SITE, s);
    ASSERT_GE(id, 0);
    EXPECT_NEAR(d->site_xpos[3 * id + 2], 0.0, 1e-4) << s;
  }
  EXPECT_EQ(m->opt.timestep, 0.0005);
}

TEST(ModelOpt, OptimiserModelHasThePapersSixteenCoordinates) {
  char err[1000] = "";
  mjModel* m = mj_loadXML((std::string(COSMOS_MODEL_DIR) + "/cosmos_opt.xml").c_str(), nullptr,
                          err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  EXPECT_EQ(m->nq, 16);
  EXPECT_EQ(m->nv, 16);
  for (int j = 0; j < 10; ++j) EXPECT_STREQ(mj_id2name(m, mjOBJ_JOINT, 6 + j), kJoints[j]);
  // Same robot: same total mass as the simulator's model.
  char err2[1000] = "";
  mjModel* s = mj_loadXML((std::string(COSMOS_MODEL_DIR) + "/cosmos.xml").c_str(), nullptr,
                          err2, sizeof err2);
  ASSERT_NE(s, nullptr) << err2;
  double ms = 0, mo = 0;
  for (int b = 1; b < m->nbody; ++b) mo += m->body_mass[b];
  for (int b = 1; b < s->nbody; ++b) ms += s->body_mass[b];
  EXPECT_NEAR(mo, ms, 1e-9);
  mj_deleteModel(s);
  mj_deleteModel(m);
}
