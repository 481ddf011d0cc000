// offline_opt CONFIG.json --out DIR
// Solves the gaits of CONFIG (the paper's multi-step whole-body NLP on Ipopt) and
// writes DIR/report.json plus one trajectory JSON per gait. Exit codes: 0 all gaits
// converged (or --help); 1 a gait did not converge (named on stderr); 2 bad input.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "export.hpp"
#include "run.hpp"

namespace {

constexpr const char* kUsage =
    "usage: offline_opt CONFIG.json --out DIR\n"
    "       offline_opt --list-config-keys   (every config key, as JSON: config, formulation, gait)\n"
    "Solves the gaits of CONFIG.json (offline_opt/README.md lists every key) and writes\n"
    "DIR/report.json and DIR/<gait>.json; with \"header_out\" in CONFIG also the gait-library\n"
    "header. Exit codes: 0 every gait converged, 1 a gait did not converge, 2 bad input.\n";

int usage(const char* why) {
  std::fprintf(stderr, "offline_opt: %s\n%s", why, kUsage);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cosmos::opt;
  std::string cfg_path, out_dir;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  }
  if (argc == 2 && !std::strcmp(argv[1], "--list-config-keys")) {
    std::printf("%s\n", config_keys_json().c_str());
    return 0;
  }
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      out_dir = argv[++i];
    } else if (argv[i][0] == '-') {
      return usage((std::string("unknown option ") + argv[i]).c_str());
    } else if (cfg_path.empty()) {
      cfg_path = argv[i];
    } else {
      return usage("more than one config file given");
    }
  }
  if (cfg_path.empty() || out_dir.empty()) return usage("CONFIG.json and --out DIR are required");
  Config cfg;
  std::string err;
  if (!load_config(cfg_path, &cfg, &err)) {
    std::fprintf(stderr, "offline_opt: %s\n", err.c_str());
    return 2;
  }
  // One BLAS thread, whatever `threads` says: OpenBLAS's threads spin while idle (up to a
  // third of the CPU as system time), MUMPS's fronts here are too small to gain from
  // them (cold 1 m/s: 12.7 vs 12.9 s wall), and one thread keeps every run bit-identical.
  set_blas_threads(1);
  if (!check_ipopt_options(cfg.ipopt_options, &err)) {
    std::fprintf(stderr, "offline_opt: %s\n", err.c_str());
    return 2;
  }
  cosmos::dyn::RobotModel model;
  RobotExtras ex;
  if (!load_robot(cfg.model, &model, &ex, &err)) {
    std::fprintf(stderr, "offline_opt: %s\n", err.c_str());
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "offline_opt: cannot create %s: %s\n", out_dir.c_str(), ec.message().c_str());
    return 2;
  }
  // The header's folder is made before the solves, so that a bad header_out fails at once
  // rather than after a library's worth of solving.
  if (!cfg.header_out.empty()) {
    const std::filesystem::path hdir = std::filesystem::path(cfg.header_out).parent_path();
    if (!hdir.empty()) std::filesystem::create_directories(hdir, ec);
    if (ec) {
      std::fprintf(stderr, "offline_opt: cannot create %s: %s\n", hdir.c_str(), ec.message().c_str());
      return 2;
    }
  }
  // Outputs are rewritten after every gait, so an interrupted sweep keeps its results. A
  // failed solve never replaces a good one: DIR/<gait>.json and DIR/report.json hold only
  // what converged (report.json describes the stored solutions beside it); a gait that did
  // not converge goes to <gait>.failed.json, and from then on this run's report to
  // report.failed.json, for diagnosis. A good result removes the failed copy it supersedes.
  bool run_failed = false;
  auto write_outputs = [&](const std::vector<GaitOutcome>& so_far) {
    if (!err.empty()) return;
    const GaitOutcome& g = so_far.back();
    run_failed = run_failed || !g.converged;
    const std::string base = out_dir + "/" + g.spec.name;
    err = write_file_atomic(base + (g.converged ? ".json" : ".failed.json"), trajectory_json(g));
    if (err.empty() && g.converged) std::remove((base + ".failed.json").c_str());
    if (err.empty())
      err = write_file_atomic(out_dir + (run_failed ? "/report.failed.json" : "/report.json"),
                              report_json(cfg, so_far));
    if (err.empty() && !run_failed) std::remove((out_dir + "/report.failed.json").c_str());
  };
  const std::vector<GaitOutcome> out = run_all(cfg, model, ex, write_outputs);
  if (!err.empty()) {
    std::fprintf(stderr, "offline_opt: %s\n", err.c_str());
    return 2;
  }
  int failed = 0;
  for (const auto& o : out)
    if (!o.converged) {
      std::fprintf(stderr, "offline_opt: gait '%s' did not converge (%s, max violation %.2e in %s)\n",
                   o.spec.name.c_str(), o.result.status.c_str(), o.result.max_violation,
                   o.result.worst_set.c_str());
      ++failed;
    }
  std::fprintf(stderr, "offline_opt: %zu gaits, %d failed; report %s/%s\n", out.size(), failed,
               out_dir.c_str(), failed ? "report.failed.json (report.json left as it was)"
                                       : "report.json");
  if (failed) {
    if (!cfg.header_out.empty())
      std::fprintf(stderr, "offline_opt: header %s NOT written (previous one left intact)\n",
                   cfg.header_out.c_str());
    return 1;
  }
  if (!cfg.header_out.empty()) {
    err = export_header(cfg, model, ex, out);
    if (!err.empty()) {
      std::fprintf(stderr, "offline_opt: header export failed: %s\n", err.c_str());
      return 1;
    }
    std::fprintf(stderr, "offline_opt: wrote %s\n", cfg.header_out.c_str());
  }
  return 0;
}
