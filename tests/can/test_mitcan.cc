// Codec and range-table tests of the MIT-mode protocol.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "mitcan.h"

namespace {

const mitcan_range *MC() { return mitcan_range_get(MITCAN_MINI_CHEETAH); }

std::vector<uint8_t> Pack(const mitcan_range *r, mitcan_cmd c,
                          unsigned *flags = nullptr) {
  std::vector<uint8_t> out(8);
  unsigned f = mitcan_pack_cmd(r, &c, out.data());
  if (flags) *flags = f;
  return out;
}

double Lsb(double lo, double hi, int bits) {
  return (hi - lo) / static_cast<double>((1u << bits) - 1u);
}

TEST(MitCodecTest, PacksZeroCommandToGoldenFrame) {
  // p, v, t codes 32768, 2048, 2048 (midpoints rounded up); kp = kd = 0.
  EXPECT_EQ(Pack(MC(), {0, 0, 0, 0, 0}),
            (std::vector<uint8_t>{0x80, 0x00, 0x80, 0x00, 0x00, 0x00, 0x08, 0x00}));
}

TEST(MitCodecTest, PacksMixedCommandToGoldenFrame) {
  // p=1 -> 35389 (0x8A3D), v=3 -> 2142 (0x85E), kp=100 -> 819 (0x333),
  // kd=1 -> 819 (0x333), t=5 -> 2616 (0xA38); worked by hand from the
  // firmware's bit layout.
  EXPECT_EQ(Pack(MC(), {1.0, 3.0, 100.0, 1.0, 5.0}),
            (std::vector<uint8_t>{0x8A, 0x3D, 0x85, 0xE3, 0x33, 0x33, 0x3A, 0x38}));
}

TEST(MitCodecTest, PacksExtremesToGoldenFrame) {
  EXPECT_EQ(Pack(MC(), {12.5, -65.0, 500.0, 0.0, -18.0}),
            (std::vector<uint8_t>{0xFF, 0xFF, 0x00, 0x0F, 0xFF, 0x00, 0x00, 0x00}));
}

TEST(MitCodecTest, ClampsVelocityBeforePacking) {
  unsigned f = 0;
  auto a = Pack(MC(), {0, 1000.0, 0, 0, 0}, &f);
  EXPECT_EQ(a, Pack(MC(), {0, 65.0, 0, 0, 0}));
  EXPECT_EQ(f, static_cast<unsigned>(MITCAN_CLAMPED_V));
  // Without the clamp the firmware formula would overflow 12 bits and spill
  // into the kp field; check kp stays 0.
  EXPECT_EQ(a[3] & 0x0F, 0);
  EXPECT_EQ(a[4], 0);
}

TEST(MitCodecTest, ClampsEveryFieldAndReportsWhich) {
  unsigned f = 0;
  Pack(MC(), {-100, 0, 900, -1, 50}, &f);
  EXPECT_EQ(f, static_cast<unsigned>(MITCAN_CLAMPED_P | MITCAN_CLAMPED_KP |
                                     MITCAN_CLAMPED_KD | MITCAN_CLAMPED_T));
}

TEST(MitCodecTest, NonFiniteInputGivesZeroTorqueCommand) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<uint8_t> zero(8);
  mitcan_pack_zero_torque(MC(), zero.data());
  const mitcan_cmd bad[] = {{nan, 0, 10, 1, 1}, {0, inf, 10, 1, 1},
                            {0, 0, -inf, 1, 1}, {0, 0, 10, nan, 1},
                            {0, 0, 10, 1, inf}};
  for (const auto &c : bad) {
    unsigned f = 0;
    EXPECT_EQ(Pack(MC(), c, &f), zero);
    EXPECT_EQ(f, static_cast<unsigned>(MITCAN_NONFINITE));
  }
  mitcan_cmd back;
  ASSERT_EQ(mitcan_unpack_cmd(MC(), zero.data(), 8, &back), MITCAN_OK);
  EXPECT_EQ(back.kp, 0.0);
  EXPECT_EQ(back.kd, 0.0);
  EXPECT_LE(std::fabs(back.t), 0.5 * Lsb(-18, 18, 12) + 1e-12);
}

TEST(MitCodecTest, NeverEmitsASpecialFrameForACommand) {
  // All fields at their maxima would be FF.. FF FF; t one code lower, FE
  // (the zero-position command). The packer must step around it.
  const mitcan_range *r = MC();
  for (double t : {18.0, 17.99, 17.98, 17.97}) {
    auto f = Pack(r, {12.5, 65.0, 500.0, 5.0, t});
    EXPECT_EQ(mitcan_special_kind(f.data(), 8), MITCAN_SPECIAL_NONE) << t;
  }
}

TEST(MitCodecTest, SpecialFramesMatchFirmware) {
  uint8_t f[8];
  mitcan_pack_special(MITCAN_SPECIAL_ENTER, f);
  EXPECT_EQ(std::vector<uint8_t>(f, f + 8),
            (std::vector<uint8_t>{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC}));
  EXPECT_EQ(mitcan_special_kind(f, 8), MITCAN_SPECIAL_ENTER);
  mitcan_pack_special(MITCAN_SPECIAL_EXIT, f);
  EXPECT_EQ(f[7], 0xFD);
  EXPECT_EQ(mitcan_special_kind(f, 8), MITCAN_SPECIAL_EXIT);
  mitcan_pack_special(MITCAN_SPECIAL_ZERO, f);
  EXPECT_EQ(f[7], 0xFE);
  EXPECT_EQ(mitcan_special_kind(f, 8), MITCAN_SPECIAL_ZERO);
  EXPECT_EQ(mitcan_special_kind(f, 7), MITCAN_SPECIAL_NONE);
  f[3] = 0xFE;
  EXPECT_EQ(mitcan_special_kind(f, 8), MITCAN_SPECIAL_NONE);
}

TEST(MitCodecTest, CommandRoundTripErrsAtMostHalfAnLsb) {
  std::mt19937 rng(7);
  for (int a = 0; a < MITCAN_NUM_ACTUATORS; ++a) {
    const mitcan_range *r = mitcan_range_get(static_cast<mitcan_actuator>(a));
    std::uniform_real_distribution<double> P(r->p_min, r->p_max),
        V(r->v_min, r->v_max), KP(r->kp_min, r->kp_max),
        KD(r->kd_min, r->kd_max), T(r->t_min, r->t_max);
    const double ep = 0.5 * Lsb(r->p_min, r->p_max, 16) * (1 + 1e-9);
    const double ev = 0.5 * Lsb(r->v_min, r->v_max, 12) * (1 + 1e-9);
    const double ekp = 0.5 * Lsb(r->kp_min, r->kp_max, 12) * (1 + 1e-9);
    const double ekd = 0.5 * Lsb(r->kd_min, r->kd_max, 12) * (1 + 1e-9);
    const double et = 0.5 * Lsb(r->t_min, r->t_max, 12) * (1 + 1e-9);
    for (int i = 0; i < 20000; ++i) {
      mitcan_cmd c{P(rng), V(rng), KP(rng), KD(rng), T(rng)}, b{};
      uint8_t f[8];
      unsigned fl = mitcan_pack_cmd(r, &c, f);
      if (fl) continue;  // the one special-frame neighbourhood at the maxima
      ASSERT_EQ(mitcan_unpack_cmd(r, f, 8, &b), MITCAN_OK);
      ASSERT_LE(std::fabs(b.p - c.p), ep) << r->name;
      ASSERT_LE(std::fabs(b.v - c.v), ev) << r->name;
      ASSERT_LE(std::fabs(b.kp - c.kp), ekp) << r->name;
      ASSERT_LE(std::fabs(b.kd - c.kd), ekd) << r->name;
      ASSERT_LE(std::fabs(b.t - c.t), et) << r->name;
    }
  }
}

TEST(MitCodecTest, ReplyRoundTripErrsAtMostHalfAnLsbForAllLengths) {
  std::mt19937 rng(11);
  for (int a = 0; a < MITCAN_NUM_ACTUATORS; ++a) {
    const mitcan_range *r = mitcan_range_get(static_cast<mitcan_actuator>(a));
    std::uniform_real_distribution<double> P(r->p_min, r->p_max),
        V(r->v_min, r->v_max), T(r->t_min, r->t_max);
    for (uint8_t len = 6; len <= 8; ++len) {
      for (int i = 0; i < 5000; ++i) {
        mitcan_reply in{}, out{};
        in.id = static_cast<uint8_t>(1 + i % 10);
        in.len = len;
        in.p = P(rng);
        in.v = V(rng);
        in.t = T(rng);
        in.vbus = 48.0;
        in.temp_c = -5;
        in.error = MITCAN_ERR_OVER_CURRENT;
        uint8_t f[8];
        ASSERT_EQ(mitcan_pack_reply(r, &in, f), len);
        ASSERT_EQ(mitcan_parse_reply(r, f, len, &out), MITCAN_OK);
        EXPECT_EQ(out.id, in.id);
        EXPECT_EQ(out.len, len);
        ASSERT_LE(std::fabs(out.p - in.p), 0.5 * Lsb(r->p_min, r->p_max, 16) * 1.000001);
        ASSERT_LE(std::fabs(out.v - in.v), 0.5 * Lsb(r->v_min, r->v_max, 12) * 1.000001);
        ASSERT_LE(std::fabs(out.t - in.t), 0.5 * Lsb(r->t_min, r->t_max, 12) * 1.000001);
        EXPECT_DOUBLE_EQ(out.current, out.t / (r->kt * r->gear));
        EXPECT_EQ(out.has_vbus, len == 7);
        EXPECT_EQ(out.has_temp, len == 8);
        if (len == 7) {
          EXPECT_DOUBLE_EQ(out.vbus, 48.0);
        }
        if (len == 8) {
          EXPECT_EQ(out.temp_c, -5);
          EXPECT_EQ(out.error, MITCAN_ERR_OVER_CURRENT);
        }
      }
    }
  }
}

TEST(MitCodecTest, ParsesGoldenMiniCheetahReply) {
  const uint8_t f[6] = {0x03, 0x80, 0x00, 0x80, 0x08, 0x00};
  mitcan_reply r;
  ASSERT_EQ(mitcan_parse_reply(MC(), f, 6, &r), MITCAN_OK);
  EXPECT_EQ(r.id, 3);
  EXPECT_NEAR(r.p, 32768 * 25.0 / 65535 - 12.5, 1e-12);
  EXPECT_NEAR(r.v, 2048 * 130.0 / 4095 - 65.0, 1e-12);
  EXPECT_NEAR(r.t, 2048 * 36.0 / 4095 - 18.0, 1e-12);
  EXPECT_NEAR(r.current, r.t / 0.48, 1e-12);
}

TEST(MitCodecTest, ParsesGoldenEightByteReplyWithTemperatureAndError) {
  const mitcan_range *r = mitcan_range_get(MITCAN_AK80_9_V2);
  const uint8_t f[8] = {0x07, 0xFF, 0xFF, 0x00, 0x0F, 0xFF, 0xD8, 0x01};
  mitcan_reply o;
  ASSERT_EQ(mitcan_parse_reply(r, f, 8, &o), MITCAN_OK);
  EXPECT_EQ(o.id, 7);
  EXPECT_DOUBLE_EQ(o.p, 12.5);
  EXPECT_DOUBLE_EQ(o.v, -50.0);
  EXPECT_DOUBLE_EQ(o.t, 18.0);
  EXPECT_EQ(o.temp_c, -40);
  EXPECT_EQ(o.error, MITCAN_ERR_OVER_TEMP);
}

TEST(MitCodecTest, RejectsWrongReplyLengths) {
  uint8_t f[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  mitcan_reply o;
  for (size_t len : {0u, 1u, 5u, 9u, 64u}) {
    EXPECT_EQ(mitcan_parse_reply(MC(), f, len, &o), MITCAN_EBADLEN) << len;
  }
  EXPECT_EQ(mitcan_parse_reply(MC(), nullptr, 6, &o), MITCAN_ENULL);
  mitcan_cmd c;
  EXPECT_EQ(mitcan_unpack_cmd(MC(), f, 6, &c), MITCAN_EBADLEN);
}

TEST(MitRangeTest, TablesAreOrderedAndCosmosMatchesTableOne) {
  for (int a = 0; a < MITCAN_NUM_ACTUATORS; ++a) {
    const mitcan_range *r = mitcan_range_get(static_cast<mitcan_actuator>(a));
    ASSERT_NE(r, nullptr);
    EXPECT_LT(r->p_min, r->p_max);
    EXPECT_LT(r->v_min, r->v_max);
    EXPECT_LT(r->kp_min, r->kp_max);
    EXPECT_LT(r->kd_min, r->kd_max);
    EXPECT_LT(r->t_min, r->t_max);
    EXPECT_GT(r->kt, 0.0);
    EXPECT_GE(r->gear, 1.0);
    EXPECT_GE(r->reply_len, 6);
    EXPECT_LE(r->reply_len, 8);
    mitcan_actuator found;
    ASSERT_EQ(mitcan_range_find(r->name, &found), 0);
    EXPECT_EQ(found, a);
  }
  const mitcan_range *c = mitcan_range_get(MITCAN_COSMOS);
  EXPECT_DOUBLE_EQ(c->t_max, 200.0);
  EXPECT_DOUBLE_EQ(c->t_min, -200.0);
  EXPECT_DOUBLE_EQ(c->v_max, 3.0 * M_PI);
  EXPECT_EQ(mitcan_range_get(MITCAN_NUM_ACTUATORS), nullptr);
  mitcan_actuator x;
  EXPECT_EQ(mitcan_range_find("ak99", &x), -1);
}

TEST(MitRangeTest, AkVariantsDifferWhereTheFirmwaresDiffer) {
  const mitcan_range *v1 = mitcan_range_get(MITCAN_AK80_9_V1_1);
  const mitcan_range *v2 = mitcan_range_get(MITCAN_AK80_9_V2);
  const mitcan_range *a6 = mitcan_range_get(MITCAN_AK80_6_V2);
  EXPECT_EQ(v1->reply_len, 6);
  EXPECT_EQ(v2->reply_len, 8);
  EXPECT_DOUBLE_EQ(v2->gear, 9.0);
  EXPECT_DOUBLE_EQ(a6->gear, 6.0);
  EXPECT_DOUBLE_EQ(a6->t_max, 12.0);
}

TEST(MitQuantTest, FloatToUintClampsAndHandlesNaN) {
  EXPECT_EQ(mitcan_float_to_uint(-1e300, -1, 1, 12), 0u);
  EXPECT_EQ(mitcan_float_to_uint(1e300, -1, 1, 12), 4095u);
  EXPECT_EQ(mitcan_float_to_uint(std::nan(""), -1, 1, 12), 0u);
  EXPECT_EQ(mitcan_float_to_uint(1.0, -1, 1, 16), 65535u);
  EXPECT_DOUBLE_EQ(mitcan_uint_to_float(65535u, -1, 1, 16), 1.0);
  EXPECT_DOUBLE_EQ(mitcan_uint_to_float(0u, -1, 1, 16), -1.0);
}

}  // namespace
