// In-process closed loop: MuJoCo (models/cosmos.xml) + rtc_core at 1 kHz. The test links
// MuJoCo; the core never does. Each tick: read the model's sensors into rtc_sensors,
// rtc_step, apply the MIT-style command for one control period (2 physics steps).
#pragma once
#include <mujoco/mujoco.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

extern "C" {
#include "rtc/rtc.h"
#include "rtc_gaitlib.h"
#include "rtc_velest.h"
}

namespace rtc_test {

struct Phase {
  int mode;         // RTC_MODE_*
  double duration;  // s
  double v_target;  // m/s
  double push[3] = {0, 0, 0};  // force on the torso CoM, world, N, from push_at for push_for s
  double push_at = 0, push_for = 0;
  // Piecewise-linear v_target (t s into the phase, m/s); empty: v_target throughout.
  std::vector<std::pair<double, double>> profile;
};

struct Stats {
  double z_min = 1e9, z_max = -1e9;        // torso origin height, m
  double roll_min = 1e9, roll_max = -1e9;  // rad
  double pitch_min = 1e9, pitch_max = -1e9;
  double x_final = 0, y_final = 0, yaw_final = 0;
  double vx_mean = 0;   // mean forward speed over the last phase, m/s
  double x_mean = 0, z_mean = 0;  // mean torso origin x and height over the phase, m
  double vx_err_max = 0;  // max |1 s moving mean of vx - v_target| after the first 2 s, m/s
  int steps = 0;        // stance switches
  int touchdowns = 0;   // switches triggered by the F/T detector (phase < 1)
  uint32_t faults = 0;
  int final_mode = 0;
  bool fell = false;    // torso origin below 0.35 m, or roll or pitch beyond 1 rad
  double sim_time = 0;
};

class Harness {
 public:
  // Returns "" or an error. params: the controller gains.
  std::string init(const std::string& model_path, const rtc_params& params);
  ~Harness();
  // Runs the phases back to back; per-phase stats in out (one per phase). If csv is
  // non-empty, logs every 10 ms.
  void run(const std::vector<Phase>& phases, std::vector<Stats>* out, const std::string& csv = "");
  mjModel* model() { return m_; }
  mjData* data() { return d_; }
  rtc_controller* controller() { return &ctl_; }
  void read_sensors(rtc_sensors* s);
  // true: the velocity input comes from the invariant EKF (rtc_velest) fed with the
  // model's IMU, joint and ankle F/T sensors; false: MuJoCo's ground truth.
  bool use_estimator = false;
  bool shadow_estimator = false;
  // Called after every control tick's physics steps (e.g. gait_compare.hpp's recorder).
  std::function<void(Harness&, const rtc_output&)> on_tick;
  bool verbose = false;  // new faults (with the joint angles) on stderr  // run the estimator, measure its error, feed ground truth
  double v_err_max = 0, v_err_sum2 = 0;  // estimator - ground truth, horizontal, m/s
  long v_err_n = 0;
  // FNV-1a over the bits of every tick's rtc_output (command and status fields): two runs
  // with equal digests commanded the same motors bit for bit, which the printed summaries,
  // rounded to a few digits, cannot show.
  uint64_t digest = 1469598103934665603ull;

 private:
  void apply(const rtc_output& o);
  void add_to_digest(const rtc_output& o);
  int sensor_adr(const char* name);
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  rtc_controller ctl_{};
  rtc_velest est_{};
  int adr_q_ = 0, adr_qd_ = 0, adr_tau_ = 0, adr_quat_ = 0, adr_gyro_ = 0, adr_acc_ = 0;
  int adr_f_[2] = {0, 0}, adr_t_[2] = {0, 0}, adr_v_ = 0, adr_pos_ = 0;
};

}  // namespace rtc_test
