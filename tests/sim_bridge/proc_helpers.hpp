// Test helpers: child processes that are always cleaned up, an in-process LCM recorder,
// and a tiny JSON number reader for sim_bridge --summary files.
#pragma once
#include "cosmos_joint_cmd_t.h"
#include "cosmos_robot_state_t.h"
#include <lcm/lcm.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace simtest {

// A unique LCM URL and channel prefix per test, so tests run in parallel unheard.
inline std::string url_for(int port) {
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}
inline std::string prefix_for(const char* tag) {
  return std::string("T") + std::to_string(getpid()) + "_" + tag + "_";
}

// A child process; killed (TERM, then KILL) when the object dies, e.g. on a failed ASSERT.
class Proc {
 public:
  Proc(const std::vector<std::string>& argv, const std::string& out_path = "/dev/null",
       const std::string& err_path = "/dev/null") {
    // posix_spawn, not fork + freopen: the test may already run threads (recorders).
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<char*> a;
    for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    if (posix_spawn(&pid_, a[0], &fa, nullptr, a.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~Proc() { stop(); }
  // Sends sig to the child (still running); wait() then gives its exit code.
  void signal(int sig) {
    if (pid_ > 0) kill(pid_, sig);
  }
  // Waits up to timeout_s; returns the exit code, or -1 on timeout (the child is killed).
  int wait(double timeout_s) {
    if (pid_ <= 0) return rc_;
    auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = 0;
        rc_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        return rc_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    stop();
    return -1;
  }
  void stop() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    for (int i = 0; i < 200; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = 0;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = 0;
  }

 private:
  pid_t pid_ = -1;
  int rc_ = -1;
};

// Records every message on the given channels (raw bytes) from its own thread.
class Recorder {
 public:
  // A large socket buffer (capped by net.core.rmem_max) lets a busy machine starve the
  // recording thread for a while without dropping datagrams.
  Recorder(const std::string& url, const std::vector<std::string>& channels) {
    const std::string big = url + (url.find('?') == std::string::npos ? "?" : "&") +
                            "recv_buf_size=4194304";
    lcm_ = lcm_create(big.c_str());
    for (const std::string& ch : channels) {
      lcm_subscription_t* s = lcm_subscribe(lcm_, ch.c_str(), &Recorder::on_msg, this);
      lcm_subscription_set_queue_capacity(s, 100000);
    }
    thread_ = std::thread([this] {
      while (!stop_) lcm_handle_timeout(lcm_, 20);
    });
  }
  ~Recorder() {
    stop_ = true;
    thread_.join();
    lcm_destroy(lcm_);
  }
  bool ok() const { return lcm_ != nullptr; }
  std::vector<std::vector<uint8_t>> messages(const std::string& ch) {
    std::lock_guard<std::mutex> g(mu_);
    return msgs_[ch];
  }

 private:
  static void on_msg(const lcm_recv_buf_t* rb, const char* ch, void* self_v) {
    Recorder* self = static_cast<Recorder*>(self_v);
    const uint8_t* p = static_cast<const uint8_t*>(rb->data);
    std::lock_guard<std::mutex> g(self->mu_);
    self->msgs_[ch].emplace_back(p, p + rb->data_size);
  }
  lcm_t* lcm_ = nullptr;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mu_;
  std::map<std::string, std::vector<std::vector<uint8_t>>> msgs_;
};

// An in-process lockstep commander: holds the stand pose (kp 800, kd 10, like pd_hold), but for chosen seqs sends
// whatever bytes `tamper` returns instead (empty: the normal answer).
class Commander {
 public:
  using Tamper = std::function<std::vector<std::vector<uint8_t>>(long long seq,
                                                                 const std::vector<uint8_t>& good)>;
  Commander(const std::string& url, const std::string& pre, Tamper t)
      : tamper_(std::move(t)), ch_cmd_(pre + "CMD") {
    lcm_ = lcm_create(url.c_str());
    lcm_subscribe(lcm_, (pre + "STATE").c_str(), &Commander::on_state, this);
    const double stand[10] = {0, 0, -0.35, 0.70, -0.35, 0, 0, -0.35, 0.70, -0.35};
    std::memset(&hold_, 0, sizeof hold_);
    for (int j = 0; j < 10; ++j) {
      hold_.q_des[j] = stand[j];
      hold_.kp[j] = 800;
      hold_.kd[j] = 10;
    }
    thread_ = std::thread([this] {
      while (!stop_) lcm_handle_timeout(lcm_, 20);
    });
  }
  ~Commander() {
    stop_ = true;
    thread_.join();
    lcm_destroy(lcm_);
  }
  // Decoded states and the raw bytes of the first copy of each, by seq.
  std::map<long long, cosmos_robot_state_t> states() {
    std::lock_guard<std::mutex> g(mu_);
    return states_;
  }
  std::vector<std::vector<uint8_t>> raw_states() {
    std::lock_guard<std::mutex> g(mu_);
    std::vector<std::vector<uint8_t>> out;
    for (auto& kv : raw_) out.push_back(kv.second);
    return out;
  }

 private:
  static void on_state(const lcm_recv_buf_t* rb, const char*, void* self_v) {
    Commander* c = static_cast<Commander*>(self_v);
    cosmos_robot_state_t s;
    if (cosmos_robot_state_t_decode(rb->data, 0, static_cast<int>(rb->data_size), &s) <= 0)
      return;
    {
      std::lock_guard<std::mutex> g(c->mu_);
      c->states_[s.seq] = s;
      const uint8_t* p = static_cast<const uint8_t*>(rb->data);
      c->raw_.emplace(s.seq, std::vector<uint8_t>(p, p + rb->data_size));
    }
    c->hold_.seq = s.seq;
    std::vector<uint8_t> good(cosmos_joint_cmd_t_encoded_size(&c->hold_));
    cosmos_joint_cmd_t_encode(good.data(), 0, static_cast<int>(good.size()), &c->hold_);
    // A repeated seq is the bridge recovering a lost answer: answer it again, untampered
    // (tampering twice would make the second copy settle the next tick too).
    const bool repeat = c->answered_.count(s.seq) > 0;
    c->answered_.insert(s.seq);
    std::vector<std::vector<uint8_t>> out;
    if (!repeat) out = c->tamper_(s.seq, good);
    if (out.empty()) out.push_back(good);
    for (const auto& m : out)
      lcm_publish(c->lcm_, c->ch_cmd_.c_str(), m.data(), static_cast<unsigned>(m.size()));
  }
  Tamper tamper_;
  std::string ch_cmd_;
  lcm_t* lcm_;
  cosmos_joint_cmd_t hold_;
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::map<long long, cosmos_robot_state_t> states_;
  std::map<long long, std::vector<uint8_t>> raw_;
  std::set<long long> answered_;
  std::thread thread_;
};

inline std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The number after "key": in a flat JSON object; NaN if absent.
inline double json_number(const std::string& json, const std::string& key) {
  size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return 0.0 / 0.0;
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}

inline std::string tmp_path(const std::string& name) {
  const char* d = std::getenv("TMPDIR");
  return std::string(d ? d : "/tmp") + "/simtest_" + std::to_string(getpid()) + "_" + name;
}

}  // namespace simtest
