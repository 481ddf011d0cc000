// bootstrap_gaits: writes a gait-library header of BOOTSTRAP gaits (status
// "bootstrap_not_optimised", made with the controller's own leg IK), for bringing up a
// model that offline_opt has not solved yet. The committed library
// (gaitlib/include/cosmos_gaitlib.h) is offline_opt's: its header names the command that
// regenerates it. --out is required so that no default path overwrites it.
#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>

#include "bootstrap_gaits.hpp"
#include "gaitlib_writer.hpp"

static const char kUsage[] =
    "usage: bootstrap_gaits --out HEADER.h [--model models/cosmos.xml]\n"
    "Writes BOOTSTRAP (not optimised) gaits for the model as a gait-library header.\n"
    "Exit: 0 written, 1 model or write failure, 2 bad arguments.\n";

int main(int argc, char** argv) {
  std::string model = COSMOS_SOURCE_DIR "/models/cosmos.xml";
  std::string out;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (!std::strcmp(argv[i], "--model") && i + 1 < argc) {
      model = argv[++i];
    } else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::fprintf(stderr, "bootstrap_gaits: unknown argument '%s' (see --help)\n", argv[i]);
      return 2;
    }
  }
  if (out.empty()) {
    std::fprintf(stderr, "bootstrap_gaits: --out HEADER.h is required (see --help)\n");
    return 2;
  }
  char err[1000] = "";
  mjModel* m = mj_loadXML(model.c_str(), nullptr, err, sizeof err);
  if (!m) {
    std::fprintf(stderr, "bootstrap_gaits: cannot load %s: %s\n", model.c_str(), err);
    return 1;
  }
  cosmos::BootstrapOptions opt;
  std::vector<cosmos::GaitData> gaits;
  std::string e = cosmos::make_bootstrap_gaits(m, opt, &gaits);
  cosmos::Provenance p;
  p.model_hash = cosmos::model_hash(model);
  p.generator = "bootstrap_gaits 0.1.0 (NOT optimised)";
  p.options_json = opt.to_json();
  p.regenerate = "build/tools/bootstrap_gaits/bootstrap_gaits --out " + out;
  char ts[32];
  std::time_t now = std::time(nullptr);
  std::strftime(ts, sizeof ts, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  p.created_utc = ts;
  if (e.empty()) e = cosmos::write_gaitlib_header(m, p, gaits, out);
  mj_deleteModel(m);
  if (!e.empty()) {
    std::fprintf(stderr, "bootstrap_gaits: %s\n", e.c_str());
    return 1;
  }
  std::printf("bootstrap_gaits: wrote %zu bootstrap gaits to %s (model hash %s)\n", gaits.size(),
              out.c_str(), p.model_hash.c_str());
  return 0;
}
