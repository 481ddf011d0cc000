// The gait-library writer contract (gaitlib/writer) and the build's model-hash check.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <mujoco/mujoco.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "bootstrap_gaits.hpp"
#include "gaitlib_writer.hpp"
#include "sha256.hpp"

extern "C" {
#include "cosmos_gaitlib.h"
}

namespace {

const std::string kModel = COSMOS_MODEL_DIR "/cosmos.xml";

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Drops the line that carries the creation time.
std::string without_created(const std::string& text) {
  std::stringstream in(text), out;
  std::string line;
  while (std::getline(in, line))
    if (line.find("RTC_GAITLIB_CREATED_UTC") == std::string::npos) out << line << "\n";
  return out.str();
}

class WriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char err[1000];
    m = mj_loadXML(kModel.c_str(), nullptr, err, sizeof err);
    ASSERT_NE(m, nullptr) << err;
    ASSERT_EQ(cosmos::make_bootstrap_gaits(m, cosmos::BootstrapOptions{}, &gaits), "");
    prov.model_hash = cosmos::model_hash(kModel);
    prov.generator = "bootstrap_gaits 0.1.0 (NOT optimised)";
    prov.options_json = cosmos::BootstrapOptions{}.to_json();
    prov.created_utc = "test";
    path = ::testing::TempDir() + "/cosmos_gaitlib_test.h";
    std::remove(path.c_str());
  }
  void TearDown() override { mj_deleteModel(m); }
  mjModel* m = nullptr;
  std::vector<cosmos::GaitData> gaits;
  cosmos::Provenance prov;
  std::string path;
};

TEST(Sha256Test, MatchesTheFips180Vectors) {
  EXPECT_EQ(cosmos::sha256_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(cosmos::sha256_hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(ModelHashTest, CommittedHeaderCarriesTheHashOfTheModelFiles) {
  EXPECT_EQ(cosmos::model_hash(kModel), RTC_GAITLIB_MODEL_HASH);
  EXPECT_EQ(cosmos::model_hash("/nonexistent/cosmos.xml"), "");
}

// The committed header's "Regenerate:" line must name the program that made it: a
// bootstrap command there would overwrite the optimised gaits with bootstrap ones.
TEST_F(WriterTest, CommittedHeaderNamesTheCommandOfItsOwnGenerator) {
  const std::string h = slurp(COSMOS_SOURCE_DIR "/gaitlib/include/cosmos_gaitlib.h");
  const size_t at = h.find(" * Regenerate: ");
  ASSERT_NE(at, std::string::npos) << "the committed header has no Regenerate line";
  const std::string line = h.substr(at, h.find('\n', at) - at);
  const std::string gen = RTC_GAITLIB_GENERATOR;
  if (gen.rfind("bootstrap_gaits", 0) == 0) {
    prov.regenerate = line.substr(std::string(" * Regenerate: ").size(),
                                  line.size() - std::string(" * Regenerate: ").size() - 3);
    ASSERT_EQ(cosmos::write_gaitlib_header(m, prov, gaits, path), "");
    EXPECT_EQ(without_created(slurp(path)), without_created(h));
  } else {
    EXPECT_NE(line.find("offline_opt"), std::string::npos) << line;
    EXPECT_EQ(line.find("bootstrap"), std::string::npos) << line;
  }
}

TEST_F(WriterTest, HeaderCarriesTheRegenerateCommandItWasGiven) {
  prov.regenerate = "build/tools/bootstrap_gaits/bootstrap_gaits --out x.h";
  ASSERT_EQ(cosmos::write_gaitlib_header(m, prov, gaits, path), "");
  EXPECT_NE(slurp(path).find(" * Regenerate: build/tools/bootstrap_gaits/bootstrap_gaits --out x.h */"),
            std::string::npos);
}

TEST_F(WriterTest, EveryBootstrapGaitIsLabelledInTheProvenance) {
  ASSERT_EQ(cosmos::write_gaitlib_header(m, prov, gaits, path), "");
  std::string h = slurp(path);
  size_t n = 0;
  for (size_t at = h.find("\"bootstrap_not_optimised\""); at != std::string::npos;
       at = h.find("\"bootstrap_not_optimised\"", at + 1))
    ++n;
  EXPECT_EQ(n, gaits.size());
}

TEST_F(WriterTest, RejectsBadGaitsAndWritesNothing) {
  auto bad = gaits;
  bad[1].swing_z.pop_back();
  EXPECT_NE(cosmos::write_gaitlib_header(m, prov, bad, path), "");
  bad = gaits;
  bad[0].body_x[3] = NAN;
  EXPECT_NE(cosmos::write_gaitlib_header(m, prov, bad, path), "");
  bad = gaits;
  bad[0].step_time_s = 0;
  EXPECT_NE(cosmos::write_gaitlib_header(m, prov, bad, path), "");
  EXPECT_NE(cosmos::write_gaitlib_header(m, prov, {}, path), "");
  cosmos::Provenance no_hash = prov;
  no_hash.model_hash = "";
  EXPECT_NE(cosmos::write_gaitlib_header(m, no_hash, gaits, path), "");
  EXPECT_FALSE(std::ifstream(path).good()) << "a failed write must leave no file";
}

TEST_F(WriterTest, ResamplesAnySampleCountToTheHeaderResolution) {
  cosmos::BootstrapOptions o;
  o.samples = 11;
  std::vector<cosmos::GaitData> g11;
  ASSERT_EQ(cosmos::make_bootstrap_gaits(m, o, &g11), "");
  ASSERT_EQ(cosmos::write_gaitlib_header(m, prov, g11, path), "");
  EXPECT_NE(slurp(path).find("#define RTC_GAIT_COUNT 5"), std::string::npos);
}

// Runs argv (no shell) with its output discarded; returns the exit code, -1 if it could not.
int run_quietly(const std::vector<std::string>& argv) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  std::vector<char*> a;
  for (const std::string& x : argv) a.push_back(const_cast<char*>(x.c_str()));
  a.push_back(nullptr);
  pid_t pid;
  const int e = posix_spawn(&pid, a[0], &fa, nullptr, a.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  int st = 0;
  if (e != 0 || waitpid(pid, &st, 0) != pid) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST_F(WriterTest, BuildHashCheckFailsForAHeaderOfAnotherModel) {
  prov.model_hash = std::string(64, 'a');
  ASSERT_EQ(cosmos::write_gaitlib_header(m, prov, gaits, path), "");
  const std::string stamp = ::testing::TempDir() + "/hash.ok";
  const std::vector<std::string> check = {CMAKE_BIN, "-DMODEL=" + kModel, "-DHEADER=" + path,
                                          "-DSTAMP=" + stamp, "-P",
                                          COSMOS_SOURCE_DIR "/gaitlib/check_model_hash.cmake"};
  EXPECT_NE(run_quietly(check), 0);
  prov.model_hash = cosmos::model_hash(kModel);
  ASSERT_EQ(cosmos::write_gaitlib_header(m, prov, gaits, path), "");
  EXPECT_EQ(run_quietly(check), 0);
}

}  // namespace
