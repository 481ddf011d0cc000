// gait_video: an optimised gait (offline_opt's solution JSON, offline_opt/results/library/
// <gait>.json) as a short MP4 of the whole-body motion, with the paper's Figs. 3-5 beside
// it (drawn by offline_opt/scripts/plot_gaits.py, which this calls).
//   gait_video GAIT.json (--out DIR | --view) [--model F] [--fps F] [--size WxH]
//              [--slope-deg D] [--no-figures]    (the replay tools' one form, player.hpp)
// Writes DIR/<gait>.mp4 and DIR/<gait>_fig3_foot.png, _fig4_cog.png, _fig5_joints.png.
// The nodes' q are the paper's 16 coordinates (models/cosmos_opt.xml); they are shown on
// models/cosmos.xml (floor, light, tracking camera) as the same free-joint pose, at
// fixed time steps, linearly interpolated between the collocation nodes.
// Exit: 0 ok, 2 usage, bad gait file or set-up, 3 rendering or figures failed.
#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "atomic_write.hpp"
#include "options.hpp"
#include "player.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace {

constexpr double kFps = 50;

std::string usage() {
  return "usage: gait_video GAIT.json (--out DIR | --view) [options]\n"
         "  An offline_opt solution (nodes with t and q, the paper's 16 coordinates) as\n"
         "  DIR/<gait>.mp4, and Figs. 3-5 (plot_gaits.py) as DIR/<gait>_fig{3_foot,4_cog,5_joints}.png.\n"
         "  --out DIR        the folder for the video and the figures\n" +
         simb::video_options_usage(kFps) +
         "  --slope-deg D    floor tilt, |D| <= 30 (default: the gait's slope_deg in report.json\n"
         "                   beside it, or 0)\n"
         "  --no-figures     the video only\n"
         "  Prints the frame count: floor((t_last - t_first) * fps) + 1.\n";
}

struct Node {
  double t, q[16];
};

int run(const std::vector<std::string>& args) {
  std::vector<char*> v;
  for (const std::string& s : args) v.push_back(const_cast<char*>(s.c_str()));
  v.push_back(nullptr);
  pid_t pid;
  if (posix_spawn(&pid, v[0], nullptr, nullptr, v.data(), environ) != 0) return -1;
  int st = 0;
  if (waitpid(pid, &st, 0) != pid) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

int main(int argc, char** argv) {
  simb::VideoOptions vo;
  std::string gait_path;
  double slope_deg = NAN;
  bool figures = true;
  const std::vector<simb::ToolOption> own = {
      {"--slope-deg", true,
       [&](const char* v) { return simb::to_double(v, &slope_deg) && std::fabs(slope_deg) <= 30; }},
      {"--no-figures", false, [&](const char*) {
         figures = false;
         return true;
       }}};
  std::string e = simb::parse_video_args(argc, argv, kFps, own, "GAIT.json", &gait_path, &vo);
  if (e == "--help") {
    std::fputs(usage().c_str(), stdout);
    return 0;
  }
  if (!e.empty()) {
    std::fprintf(stderr, "gait_video: %s (see --help)\n", e.c_str());
    return 2;
  }
  const std::string out = vo.out;

  // The gait: nodes in time order, each with t and the 16 coordinates.
  const std::string name = fs::path(gait_path).stem().string();
  std::vector<Node> nodes;
  try {
    std::ifstream f(gait_path);
    if (!f) throw std::runtime_error("cannot open it");
    const nlohmann::json j = nlohmann::json::parse(f);
    for (const auto& n : j.at("nodes")) {
      Node nd;
      nd.t = n.at("t").get<double>();
      const auto& q = n.at("q");
      if (q.size() != 16) throw std::runtime_error("a node's q has " + std::to_string(q.size()) +
                                                   " coordinates, not 16");
      for (int k = 0; k < 16; ++k) nd.q[k] = q[k].get<double>();
      if (!nodes.empty() && nd.t < nodes.back().t)
        throw std::runtime_error("node times go backwards");
      nodes.push_back(nd);
    }
    if (nodes.size() < 2) throw std::runtime_error("fewer than 2 nodes");
    if (std::isnan(slope_deg)) {
      slope_deg = 0;
      std::ifstream rf(fs::path(gait_path).parent_path() / "report.json");
      if (rf) {
        const nlohmann::json rep = nlohmann::json::parse(rf);
        for (const auto& g : rep.at("gaits"))
          if (g.value("name", "") == name) slope_deg = g.value("slope_deg", 0.0);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gait_video: %s: %s\n", gait_path.c_str(), e.what());
    return 2;
  }

  std::error_code ec;
  if (!vo.view) fs::create_directories(out, ec);
  const std::string video = vo.view ? "the window" : (fs::path(out) / (name + ".mp4")).string();
  simb::Player p;
  e = p.open(vo, vo.view ? "gait_video " + name : video);
  if (!e.empty()) {
    std::fprintf(stderr, "gait_video: %s\n", e.c_str());
    return 2;
  }
  p.set_slope(slope_deg * M_PI / 180);
  const double t0 = nodes.front().t, span = nodes.back().t - t0;
  const long frames = simb::frame_count(span, vo.fps);
  size_t k = 0;
  for (long fr = 0; fr < frames && e.empty(); ++fr) {
    const double t = t0 + fr / vo.fps;
    while (k + 2 < nodes.size() && nodes[k + 1].t <= t) ++k;
    const Node &a = nodes[k], &b = nodes[k + 1];
    const double s = b.t > a.t ? std::min(1.0, std::max(0.0, (t - a.t) / (b.t - a.t))) : 1.0;
    double q[16];
    for (int c = 0; c < 16; ++c) q[c] = a.q[c] + s * (b.q[c] - a.q[c]);
    e = p.show_paper(q);
  }
  const std::string ce = p.close();
  if (e.empty()) e = ce;
  if (!e.empty() && e != "closed") {
    std::fprintf(stderr, "gait_video: %s\n", e.c_str());
    return 3;
  }
  std::printf("gait_video: %ld frames at %g fps (%.3f s, %zu nodes, slope %g deg) -> %s\n",
              frames, vo.fps, span, nodes.size(), slope_deg, video.c_str());
  if (!figures || vo.view) return 0;
  std::fflush(stdout);  // before the child's output

  // plot_gaits.py reads DIR/report.json and DIR/<gait>.json and writes into DIR: give it a
  // scratch DIR holding just this gait, then move Figs. 3-5 beside the video.
  const fs::path scratch = fs::path(out) / ("." + name + ".plot");
  fs::remove_all(scratch, ec);
  fs::create_directories(scratch, ec);
  fs::create_symlink(fs::absolute(gait_path), scratch / (name + ".json"), ec);
  {
    std::ofstream rep(scratch / "report.json");
    rep << nlohmann::json({{"gaits", {{{"name", name}}}}}).dump() << "\n";
  }
  const int rc = run({"/usr/bin/python3", COSMOS_PLOT_GAITS, scratch.string(), name});
  int moved = 0;
  // A failed plot replaces no figure. The scratch folder is inside out/, so the rename
  // stays on one file system.
  for (const char* fig : {"fig3_foot", "fig4_cog", "fig5_joints"}) {
    if (rc != 0) break;
    const std::string err = cosmos::commit_file_atomic(
        (scratch / (std::string(fig) + ".png")).string(),
        (fs::path(out) / (name + "_" + fig + ".png")).string());
    if (!err.empty()) std::fprintf(stderr, "gait_video: %s\n", err.c_str());
    moved += err.empty();
  }
  fs::remove_all(scratch, ec);
  if (rc != 0 || moved != 3) {
    std::fprintf(stderr, "gait_video: %s failed (exit %d, %d of 3 figures)\n", COSMOS_PLOT_GAITS,
                 rc, moved);
    return 3;
  }
  std::printf("gait_video: Figs. 3-5 -> %s/%s_fig{3_foot,4_cog,5_joints}.png\n", out.c_str(),
              name.c_str());
  return 0;
}
