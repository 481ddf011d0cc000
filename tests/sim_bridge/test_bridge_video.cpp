// Headless EGL rendering: a 1 s run writes an MP4 that ffprobe reads, and rendering
// leaves the simulated state stream unchanged. Skips loudly when EGL has no context.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include "proc_helpers.hpp"

using namespace simtest;

namespace {

// A child's stdout, run with argv (no shell: any path works).
std::string run_capture(const std::vector<std::string>& argv) {
  const std::string out = tmp_path("capture.txt");
  Proc p(argv, out);
  p.wait(60);
  std::string text = slurp(out);
  std::remove(out.c_str());
  return text;
}

struct VideoRun {
  int rc;
  std::string err;
  std::vector<std::vector<uint8_t>> states;
};

VideoRun run(int port, const char* tag, const std::string& video) {
  const std::string url = url_for(port), pre = prefix_for(tag);
  const std::string err = tmp_path(std::string(tag) + ".err");
  // The lockstep commander records: it hears every state (lost datagrams are resent).
  Commander cmd(url, pre, [](long long, const std::vector<uint8_t>&) {
    return std::vector<std::vector<uint8_t>>{};
  });
  std::vector<std::string> a = {SIM_BRIDGE_EXE, "--lcm-url", url, "--prefix", pre,
                                "--duration", "1", "--quiet", "--timeout-ms", "20000"};
  if (!video.empty()) {
    a.push_back("--video");
    a.push_back(video);
    a.push_back("--video-size");
    a.push_back("320x240");
  }
  Proc sim(a, "/dev/null", err);
  VideoRun r{sim.wait(120), "", {}};
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  r.err = slurp(err);
  std::remove(err.c_str());
  r.states = cmd.raw_states();
  return r;
}

}  // namespace

TEST(SimBridgeVideo, OneSecondRunWritesAnMp4WithFramesAndSameStates) {
  const std::string mp4 = tmp_path("stand.mp4");
  VideoRun v = run(7731, "vid", mp4);
  if (v.rc == 2 && v.err.find("EGL") != std::string::npos) {
    GTEST_SKIP() << "SKIPPED LOUDLY: EGL cannot create a context here: " << v.err;
  }
  ASSERT_EQ(v.rc, 0) << v.err;
  std::string frames = run_capture({FFPROBE_EXE, "-v", "error", "-count_frames", "-select_streams",
                                    "v:0", "-show_entries", "stream=nb_read_frames", "-of",
                                    "csv=p=0", mp4});
  EXPECT_GE(std::atoi(frames.c_str()), 30) << "ffprobe: " << frames;
  std::remove(mp4.c_str());
  VideoRun plain = run(7731, "vid", "");
  ASSERT_EQ(plain.rc, 0);
  ASSERT_EQ(v.states.size(), 1001u);
  EXPECT_TRUE(v.states == plain.states) << "rendering changed the simulation";
}

// ffmpeg runs from an argv (posix_spawnp), no shell: a path with a quote, a space and
// $(...) is written as named, and nothing in it is executed.
TEST(SimBridgeVideo, AnyPathWorksQuotesAndDollarParenIncluded) {
  const std::string dir = tmp_path("vid dir'$(touch INJECTED)'x");
  const std::string witness = "INJECTED";
  std::remove(witness.c_str());
  ASSERT_EQ(mkdir(dir.c_str(), 0755), 0) << dir;
  const std::string mp4 = dir + "/it's $(touch INJECTED).mp4";
  VideoRun v = run(7732, "vidq", mp4);
  if (v.rc == 2 && v.err.find("EGL") != std::string::npos)
    GTEST_SKIP() << "SKIPPED LOUDLY: EGL cannot create a context here: " << v.err;
  ASSERT_EQ(v.rc, 0) << v.err;
  FILE* f = std::fopen(mp4.c_str(), "rb");
  ASSERT_NE(f, nullptr) << "no video at " << mp4;
  std::fseek(f, 0, SEEK_END);
  EXPECT_GT(std::ftell(f), 1000);
  std::fclose(f);
  FILE* w = std::fopen(witness.c_str(), "r");
  EXPECT_EQ(w, nullptr) << "a shell ran the path";
  if (w) std::fclose(w);
  std::remove(mp4.c_str());
  std::remove(dir.c_str());
}
