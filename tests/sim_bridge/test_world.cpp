// The simulated world in-process: speed limit, mass scale, slope placement, ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cmd_check.hpp"
#include "world.hpp"

namespace {

std::unique_ptr<simb::World> make(const simb::WorldConfig& cfg = {}) {
  std::string err;
  auto w = simb::World::create(COSMOS_MODEL_DIR "/cosmos.xml", cfg, &err);
  EXPECT_TRUE(w) << err;
  return w;
}

cosmos_joint_cmd_t hold(const simb::World& w) {
  cosmos_joint_cmd_t c;
  std::memset(&c, 0, sizeof c);
  for (int j = 0; j < simb::kNJ; ++j) {
    c.q_des[j] = w.stand_q()[j];
    c.kp[j] = 800;
    c.kd[j] = 10;
  }
  return c;
}

double weight_on_feet(simb::World& w) {
  cosmos_sim_ground_truth_t g;
  w.read_ground_truth(0, &g);
  return g.foot_force[0][2] + g.foot_force[1][2];
}

}  // namespace

TEST(WorldTest, FullTorqueCannotDriveAJointPastTheSpeedLimit) {
  auto w = make();
  ASSERT_TRUE(w);
  cosmos_joint_cmd_t c = hold(*w);
  c.kp[1] = c.kd[1] = 0;
  c.tau_ff[1] = 200;  // l_hip_yaw: light link, ~8000 rad/s^2 at full torque
  const int dof = 6 + 1;
  double fastest = 0;
  for (int k = 0; k < 8; ++k) {  // 8 ms: unlimited, it would reach ~60 rad/s
    w->advance(c, 2);
    fastest = std::max(fastest, std::fabs(w->data()->qvel[dof]));
  }
  EXPECT_LE(fastest, 3 * M_PI * 1.02);
  EXPECT_GT(fastest, 3 * M_PI * 0.9);  // and it does get there
  EXPECT_GT(w->vel_limit_clips(), 0);
}

TEST(WorldTest, HoldCommandNeverTouchesTheSpeedLimit) {
  auto w = make();
  ASSERT_TRUE(w);
  for (int k = 0; k < 500; ++k) w->advance(hold(*w), 2);
  EXPECT_EQ(w->vel_limit_clips(), 0);
}

TEST(WorldTest, MassScaleScalesTheWeightOnTheFeet) {
  auto a = make();
  simb::WorldConfig cfg;
  cfg.mass_scale = 1.2;
  auto b = make(cfg);
  ASSERT_TRUE(a && b);
  for (int k = 0; k < 300; ++k) {
    a->advance(hold(*a), 2);
    b->advance(hold(*b), 2);
  }
  const double wa = weight_on_feet(*a), wb = weight_on_feet(*b);
  EXPECT_NEAR(wa, 27.9 * 9.81, 10.0);
  EXPECT_NEAR(wb / wa, 1.2, 0.02);
}

TEST(WorldTest, GroundTruthEnergyAndComAreConsistentAtRest) {
  auto w = make();
  ASSERT_TRUE(w);
  // A joint PD hold leaves a slow (~1 Hz), lightly damped sway: wait 3 s for it to fade.
  for (int k = 0; k < 3000; ++k) w->advance(hold(*w), 2);
  cosmos_sim_ground_truth_t g;
  w->read_ground_truth(0, &g);
  double mass = 0;
  for (int b = 1; b < w->model()->nbody; ++b) mass += w->model()->body_mass[b];
  EXPECT_NEAR(g.potential_energy, mass * 9.81 * g.com_pos[2], 0.5);
  EXPECT_LT(g.kinetic_energy, 0.05);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(g.com_vel[k], 0.0, 0.02);
  // The CoP lies between the feet, under the CoM.
  EXPECT_NEAR(g.cop[0], g.com_pos[0], 0.01);
  EXPECT_NEAR(g.cop[1], 0.0, 0.01);
  EXPECT_NEAR(g.cop[2], 0.0, 0.002);
  for (int f = 0; f < 2; ++f) {
    EXPECT_TRUE(g.foot_contact[f]);
    EXPECT_NEAR(g.foot_cop[f][1], g.foot_pos[f][1], 0.01);
  }
}

TEST(WorldTest, PushAppearsOnlyInsideItsWindow) {
  simb::WorldConfig cfg;
  simb::Push p;
  p.t_start = 0.01;
  p.force[1] = -50;
  p.duration = 0.005;
  cfg.pushes.push_back(p);
  auto w = make(cfg);
  ASSERT_TRUE(w);
  cosmos_sim_ground_truth_t g;
  int inside = 0;
  for (int k = 0; k < 30; ++k) {
    w->advance(hold(*w), 2);
    w->read_ground_truth(k, &g);
    if (g.push_force[1] == -50) ++inside;
    else EXPECT_EQ(g.push_force[1], 0.0);
  }
  EXPECT_EQ(inside, 5);
}

TEST(WorldTest, SensorPacketMatchesStandingStatics) {
  auto w = make();
  ASSERT_TRUE(w);
  for (int k = 0; k < 3000; ++k) w->advance(hold(*w), 2);
  cosmos_robot_state_t s;
  w->read_state(3000, &s);
  EXPECT_EQ(s.seq, 3000);
  EXPECT_EQ(s.utime, 3000000);
  // The accelerometer reads +g up; the gyro reads ~0; the torso is upright.
  EXPECT_NEAR(s.imu_accel[2], 9.81, 0.1);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.imu_gyro[k], 0.0, 0.05);
  EXPECT_NEAR(s.imu_quat[0], 1.0, 1e-3);
  for (int f = 0; f < 2; ++f) {
    // The shank pushes down on the foot with half the weight less the foot's own.
    EXPECT_NEAR(s.ankle_force[f][2], -(27.9 / 2 - 0.4) * 9.81, 5.0) << f;
    // The ankle's torque sensor about y equals the ankle motor's torque.
    EXPECT_NEAR(s.ankle_torque[f][1], s.tau[simb::kAnkle[f]], 0.05) << f;
  }
  // The knees carry the most torque in a bent-knee stance.
  EXPECT_GT(std::fabs(s.tau[3]), std::fabs(s.tau[2]));
  for (int j = 0; j < simb::kNJ; ++j) EXPECT_NEAR(s.q[j], w->stand_q()[j], 0.03) << j;
}

TEST(WorldTest, SensorNoiseIsSeededAndLeavesThePhysicsAlone) {
  simb::WorldConfig noisy;
  noisy.gyro_noise = 0.1;
  noisy.enc_noise = 0.01;
  noisy.seed = 3;
  auto a = make(noisy), b = make(noisy), clean = make();
  ASSERT_TRUE(a && b && clean);
  cosmos_robot_state_t sa, sb, sc;
  double gyro_sq = 0;
  for (int k = 0; k < 200; ++k) {
    a->read_state(k, &sa);
    b->read_state(k, &sb);
    clean->read_state(k, &sc);
    EXPECT_EQ(std::memcmp(&sa, &sb, sizeof sa), 0) << "same seed, other noise at " << k;
    gyro_sq += (sa.imu_gyro[0] - sc.imu_gyro[0]) * (sa.imu_gyro[0] - sc.imu_gyro[0]);
    a->advance(hold(*a), 2);
    b->advance(hold(*b), 2);
    clean->advance(hold(*clean), 2);
  }
  EXPECT_NEAR(std::sqrt(gyro_sq / 200), 0.1, 0.03);  // the requested std dev
  EXPECT_EQ(a->data()->qpos[2], clean->data()->qpos[2]);  // noise never reaches the physics
}
