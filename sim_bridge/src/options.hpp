// sim_bridge command-line options. Parsing never exits: it returns an error string that
// main prints as one line.
#pragma once
#include <string>
#include <vector>

namespace simb {

// An external force on the torso, applied at its CoM over [t_start, t_start + duration).
struct Push {
  double t_start = 0;   // s of sim time
  double force[3] = {}; // N, world frame
  double duration = 0;  // s
};

constexpr size_t kMaxPrefix = 32;   // channel names stay within rt_control's buffers
constexpr double kMaxSafeKd = 100;  // N m s/rad

struct Options {
  std::string model;                  // MJCF path
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  bool lcm_any_source = false;  // no source-address filter (an isolated host: the CAN test VM)
  std::string prefix = "COSMOS_";
  double duration = 0;                // s of sim time; 0 = run until interrupted
  double rate_hz = 1000;              // control rate
  double slope_deg = 0;               // floor tilt about y (+ = uphill along +x)
  double mass_scale = 1;              // multiplies every body's mass and inertia
  bool realtime = false;              // wall-clock paced instead of lockstep
  int timeout_ms = 2000;              // lockstep: give up waiting for a command
  int cmd_timeout_ms = 20;            // real time: damping fallback after this silence
  double latency_ms = 0;              // commands applied this late (ms) ...
  int latency_periods = 0;            // ... rounded to control periods (set by parse)
  double gyro_noise = 0, accel_noise = 0, enc_noise = 0, encvel_noise = 0; // std devs
  unsigned long long seed = 1;
  std::vector<Push> pushes;
  std::string video;                  // .mp4 (or a printf pattern like f_%04d.png)
  double video_fps = 30;
  int video_w = 640, video_h = 480;
  std::string summary;                // JSON summary path
  int gt_every = 1;                   // ground truth every N periods (0: never)
  double safe_kd = 2.0;               // N m s/rad, damping of the safe command
  bool quiet = false;
  std::string motors = "lcm";         // lcm: CMD over LCM; can: joints answer as CAN motors
  std::string can_if;                 // can: "can0,can1,..."
};

// Fills *o from argv. Returns "" on success, "--help" if help was asked, or an error.
std::string parse_options(int argc, char** argv, Options* o);
// The --help text, naming the default model as default_model_path() resolves it.
std::string usage();

// The whole of s as a finite number; false if it is not one.
bool to_double(const char* s, double* v);
// "WxH", each 16..4096 pixels; false otherwise.
bool to_size(const char* s, int* w, int* h);

// The model used without --model: an installed program's PREFIX/share/cosmos/models/
// cosmos.xml, found relative to the executable (COSMOS_INSTALLED_MODEL, so a moved install
// still finds its own), else, in the build tree, the source tree's models/cosmos.xml
// (COSMOS_DEFAULT_MODEL).
std::string default_model_path();

}  // namespace simb
