// lcmlog_replay: any run.lcmlog (lockstep or real time) as an MP4, from its ground truth
// (sim_ground_truth_t): each video frame sets the model's pose to the latest ground-truth
// sample at or before the frame's simulation time and renders it headless (Renderer).
//   lcmlog_replay LOG (--out OUT.mp4 | --view) [--model F] [--fps F] [--size WxH] [--channel CH]
// (the replay tools' one argument form, player.hpp)
// Exit: 0 ok, 2 usage or set-up (log, model, renderer), 3 no ground truth in the log.
#include <lcm/eventlog.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cosmos_sim_ground_truth_t.h"
#include "player.hpp"

namespace {

constexpr double kFps = 30;

std::string usage() {
  return "usage: lcmlog_replay LOG (--out OUT.mp4 | --view) [options]\n"
         "  Renders an LCM log's ground truth (sim_ground_truth_t) as a video, frame by frame\n"
         "  at fixed simulation-time steps (real-time runs, which render no video live, too).\n"
         "  --out FILE       the video: .mp4 (or an image pattern like f_%04d.png)\n" +
         simb::video_options_usage(kFps) +
         "  --channel CH     ground-truth channel (default: the first channel ending GROUND_TRUTH)\n"
         "  Prints the frame count; frames = floor((t_last - t_first) * fps) + 1.\n";
}

struct Sample {
  double t, slope, pos[3], quat[4], q[10];
};

bool ends_with(const std::string& s, const char* tail) {
  const size_t n = std::strlen(tail);
  return s.size() >= n && s.compare(s.size() - n, n, tail) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  simb::VideoOptions vo;
  std::string log, channel;
  const std::vector<simb::ToolOption> own = {
      {"--channel", true, [&](const char* v) { channel = v; return !channel.empty(); }}};
  std::string e = simb::parse_video_args(argc, argv, kFps, own, "LOG", &log, &vo);
  if (e == "--help") {
    std::fputs(usage().c_str(), stdout);
    return 0;
  }
  if (!e.empty()) {
    std::fprintf(stderr, "lcmlog_replay: %s (see --help)\n", e.c_str());
    return 2;
  }

  lcm_eventlog_t* el = lcm_eventlog_create(log.c_str(), "r");
  if (!el) {
    std::fprintf(stderr, "lcmlog_replay: cannot open log '%s'\n", log.c_str());
    return 2;
  }
  std::vector<Sample> gt;
  long bad = 0;
  for (lcm_eventlog_event_t* ev; (ev = lcm_eventlog_read_next_event(el)) != nullptr;
       lcm_eventlog_free_event(ev)) {
    const std::string ch(ev->channel, ev->channellen);
    if (channel.empty() && ends_with(ch, "GROUND_TRUTH")) channel = ch;
    if (ch != channel) continue;
    cosmos_sim_ground_truth_t m;
    if (cosmos_sim_ground_truth_t_decode(ev->data, 0, ev->datalen, &m) < 0) {
      ++bad;
      continue;
    }
    Sample s;
    s.t = m.sim_time;
    s.slope = m.slope;
    std::memcpy(s.pos, m.base_pos, sizeof s.pos);
    std::memcpy(s.quat, m.base_quat, sizeof s.quat);
    std::memcpy(s.q, m.q, sizeof s.q);
    cosmos_sim_ground_truth_t_decode_cleanup(&m);
    // A repeated sample (same sim time) never moves the video backwards.
    if (!gt.empty() && !(s.t > gt.back().t)) continue;
    gt.push_back(s);
  }
  lcm_eventlog_destroy(el);
  if (gt.empty()) {
    std::fprintf(stderr, "lcmlog_replay: no ground truth in '%s' (%s)\n", log.c_str(),
                 channel.empty() ? "no channel ends in GROUND_TRUTH" : channel.c_str());
    return 3;
  }

  simb::Player p;
  e = p.open(vo, vo.view ? "lcmlog_replay " + log : vo.out);
  const double t0 = gt.front().t, span = gt.back().t - t0;
  const long frames = simb::frame_count(span, vo.fps);
  size_t k = 0;
  if (e.empty()) p.set_slope(gt[0].slope);
  for (long f = 0; f < frames && e.empty(); ++f) {
    const double t = t0 + f / vo.fps;
    while (k + 1 < gt.size() && gt[k + 1].t <= t + 1e-9) ++k;
    if (gt[k].slope != p.slope()) p.set_slope(gt[k].slope);
    e = p.show(gt[k].pos, gt[k].quat, gt[k].q);
  }
  const std::string ce = p.close();
  if (e.empty()) e = ce;
  if (!e.empty() && e != "closed") {
    std::fprintf(stderr, "lcmlog_replay: %s\n", e.c_str());
    return 2;
  }
  std::printf("lcmlog_replay: %ld frames at %g fps from %zu ground-truth samples on %s "
              "(%.3f s of simulation%s) -> %s\n",
              frames, vo.fps, gt.size(), channel.c_str(), span,
              bad ? ", some undecodable" : "", vo.view ? "the window" : vo.out.c_str());
  return 0;
}
