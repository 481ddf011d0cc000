// gaitlib_gen: writes rt_control/gaitlib/cosmos_gaitlib.h with BOOTSTRAP gaits (status
// "bootstrap_not_optimised"): a library for bring-up without offline_opt.
//   gaitlib_gen [--model models/cosmos.xml] [--out rt_control/gaitlib/cosmos_gaitlib.h]
#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>

#include "bootstrap_gaits.hpp"
#include "gaitlib_writer.hpp"

int main(int argc, char** argv) {
  std::string model = COSMOS_SOURCE_DIR "/models/cosmos.xml";
  std::string out = COSMOS_SOURCE_DIR "/rt_control/gaitlib/cosmos_gaitlib.h";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--model") && i + 1 < argc) model = argv[++i];
    else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
    else {
      std::fprintf(stderr, "gaitlib_gen: unknown argument '%s' (use --model, --out)\n", argv[i]);
      return 2;
    }
  }
  char err[1000] = "";
  mjModel* m = mj_loadXML(model.c_str(), nullptr, err, sizeof err);
  if (!m) {
    std::fprintf(stderr, "gaitlib_gen: cannot load %s: %s\n", model.c_str(), err);
    return 1;
  }
  cosmos::BootstrapOptions opt;
  std::vector<cosmos::GaitData> gaits;
  std::string e = cosmos::make_bootstrap_gaits(m, opt, &gaits);
  cosmos::Provenance p;
  p.model_hash = cosmos::model_hash(model);
  p.generator = "gaitlib_gen bootstrap 0.1.0 (NOT optimised)";
  p.options_json = opt.to_json();
  char ts[32];
  std::time_t now = std::time(nullptr);
  std::strftime(ts, sizeof ts, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  p.created_utc = ts;
  if (e.empty()) e = cosmos::write_gaitlib_header(m, p, gaits, out);
  mj_deleteModel(m);
  if (!e.empty()) {
    std::fprintf(stderr, "gaitlib_gen: %s\n", e.c_str());
    return 1;
  }
  std::printf("gaitlib_gen: wrote %zu bootstrap gaits to %s (model hash %s)\n", gaits.size(),
              out.c_str(), p.model_hash.c_str());
  return 0;
}
