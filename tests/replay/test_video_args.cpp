// The replay tools' one argument form (simb::parse_video_args, player.hpp), shared by
// lcmlog_replay and gait_video: INPUT (--out PATH | --view) and the shared options in any
// order beside the tool's own; every value read whole and range-checked, every error one
// line.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "options.hpp"
#include "player.hpp"

namespace {

struct Parsed {
  std::string err, input, slope_seen;
  simb::VideoOptions vo;
  bool figures = true;
};

// Parses "tool" + args with gait_video's two own options.
Parsed parse(std::vector<std::string> args) {
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(&a[0]);
  Parsed p;
  const std::vector<simb::ToolOption> own = {
      {"--slope-deg", true,
       [&](const char* v) {
         p.slope_seen = v;
         double d;
         return simb::to_double(v, &d) && std::fabs(d) <= 30;
       }},
      {"--no-figures", false, [&](const char*) {
         p.figures = false;
         return true;
       }}};
  p.err = simb::parse_video_args(static_cast<int>(argv.size()), argv.data(), 50, own, "GAIT.json",
                                 &p.input, &p.vo);
  return p;
}

TEST(ReplayArgs, SharedAndToolOptionsInAnyOrderWithTheDefaultsElsewhere) {
  Parsed p = parse({"--no-figures", "--fps", "25", "g.json", "--slope-deg", "5", "--out", "d"});
  EXPECT_EQ(p.err, "");
  EXPECT_EQ(p.input, "g.json");
  EXPECT_EQ(p.vo.out, "d");
  EXPECT_EQ(p.vo.fps, 25);
  EXPECT_EQ(p.slope_seen, "5");
  EXPECT_FALSE(p.figures);
  EXPECT_EQ(p.vo.w, 640);
  EXPECT_EQ(p.vo.h, 480);
  EXPECT_EQ(p.vo.model, simb::default_model_path());
  EXPECT_EQ(parse({"g.json", "--view"}).vo.fps, 50);  // the tool's default
}

TEST(ReplayArgs, ANumberIsReadWholeAndRangeChecked) {
  for (const char* fps : {"abc", "30x", "", "0", "-1", "1001", "inf", "nan"})
    EXPECT_EQ(parse({"g.json", "--out", "d", "--fps", fps}).err,
              std::string("bad value for --fps: '") + fps + "'");
  for (const char* size : {"8x8", "640x480x", "640", "x480", "5000x100"})
    EXPECT_EQ(parse({"g.json", "--out", "d", "--size", size}).err,
              std::string("bad value for --size: '") + size + "'");
  EXPECT_EQ(parse({"g.json", "--out", "d", "--slope-deg", "abc"}).err,
            "bad value for --slope-deg: 'abc'");
  EXPECT_EQ(parse({"g.json", "--out", "d", "--slope-deg", "45"}).err,
            "bad value for --slope-deg: '45'");
}

TEST(ReplayArgs, OneInputAndExactlyOneOfOutAndView) {
  EXPECT_EQ(parse({"--out", "d"}).err, "GAIT.json is missing");
  EXPECT_EQ(parse({"g.json", "h.json", "--out", "d"}).err, "more than one GAIT.json: 'h.json'");
  EXPECT_EQ(parse({"g.json"}).err, "give one of --out and --view");
  EXPECT_EQ(parse({"g.json", "--out", "d", "--view"}).err, "give one of --out and --view");
}

TEST(ReplayArgs, UnknownOptionsAndMissingValuesAreOneLine) {
  EXPECT_EQ(parse({"g.json", "--out", "d", "--bogus", "1"}).err, "unknown option: --bogus");
  EXPECT_EQ(parse({"g.json", "--out"}).err, "unknown option or missing value: --out");
  EXPECT_EQ(parse({"g.json", "--view", "--fps"}).err, "unknown option or missing value: --fps");
  EXPECT_EQ(parse({"g.json", "--bogus", "--help"}).err, "--help");  // help wins anywhere
}

}  // namespace
