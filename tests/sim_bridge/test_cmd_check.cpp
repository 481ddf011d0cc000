// Unit tests of the wire-level command check used by sim_bridge.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "cmd_check.hpp"

namespace {

std::vector<uint8_t> encoded(const cosmos_joint_cmd_t& c) {
  std::vector<uint8_t> b(cosmos_joint_cmd_t_encoded_size(&c));
  cosmos_joint_cmd_t_encode(b.data(), 0, static_cast<int>(b.size()), &c);
  return b;
}

cosmos_joint_cmd_t sample() {
  cosmos_joint_cmd_t c;
  std::memset(&c, 0, sizeof c);
  c.seq = 42;
  for (int j = 0; j < 10; ++j) {
    c.q_des[j] = 0.1 * j;
    c.kp[j] = 100;
    c.kd[j] = 5;
  }
  return c;
}

}  // namespace

TEST(CmdCheckTest, AcceptsAWellFormedCommand) {
  auto b = encoded(sample());
  cosmos_joint_cmd_t out;
  ASSERT_EQ(simb::check_cmd(b.data(), static_cast<int>(b.size()), &out), simb::CmdVerdict::kOk);
  EXPECT_EQ(out.seq, 42);
  EXPECT_DOUBLE_EQ(out.q_des[9], 0.9);
  EXPECT_EQ(static_cast<int>(b.size()), simb::cmd_encoded_size());
}

TEST(CmdCheckTest, RejectsWrongSizeWrongFingerprintAndNull) {
  auto b = encoded(sample());
  cosmos_joint_cmd_t out;
  EXPECT_EQ(simb::check_cmd(b.data(), static_cast<int>(b.size()) - 1, &out),
            simb::CmdVerdict::kBadDecode);
  auto longer = b;
  longer.push_back(0);
  EXPECT_EQ(simb::check_cmd(longer.data(), static_cast<int>(longer.size()), &out),
            simb::CmdVerdict::kBadDecode);
  b[3] ^= 1;
  EXPECT_EQ(simb::check_cmd(b.data(), static_cast<int>(b.size()), &out),
            simb::CmdVerdict::kBadDecode);
  EXPECT_EQ(simb::check_cmd(nullptr, 0, &out), simb::CmdVerdict::kBadDecode);
  EXPECT_EQ(simb::check_cmd(b.data(), -5, &out), simb::CmdVerdict::kBadDecode);
}

TEST(CmdCheckTest, RejectsNaNAndInfInEveryArray) {
  for (int field = 0; field < 5; ++field) {
    for (double bad : {NAN, INFINITY, -INFINITY}) {
      cosmos_joint_cmd_t c = sample();
      double* arrays[5] = {c.tau_ff, c.q_des, c.qd_des, c.kp, c.kd};
      arrays[field][field * 2] = bad;
      auto b = encoded(c);
      cosmos_joint_cmd_t out;
      EXPECT_EQ(simb::check_cmd(b.data(), static_cast<int>(b.size()), &out),
                simb::CmdVerdict::kNonFinite)
          << "field " << field;
    }
  }
}

TEST(CmdCheckTest, SafeCommandIsPureDamping) {
  cosmos_joint_cmd_t c;
  std::memset(&c, 0x7f, sizeof c);
  simb::safe_cmd(3.0, 17, &c);
  EXPECT_EQ(c.seq, 17);
  for (int j = 0; j < 10; ++j) {
    EXPECT_EQ(c.tau_ff[j], 0.0);
    EXPECT_EQ(c.kp[j], 0.0);
    EXPECT_EQ(c.qd_des[j], 0.0);
    EXPECT_EQ(c.kd[j], 3.0);
  }
}
