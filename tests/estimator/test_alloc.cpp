// Counts heap calls made by the estimator over many ticks. The test binary is
// linked with -Wl,--wrap=malloc,... so every call to malloc/calloc/realloc/free
// from the statically linked rtc_estimator (and from this file) lands here.
#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <vector>

#include "rtc_inekf.h"
#include "rtc_inekf_contact.h"
#include "rtc_inekf_kinvel.h"
#include "synth.hpp"

namespace {
volatile bool g_counting = false;
volatile long g_calls = 0;
}  // namespace

extern "C" {
void *__real_malloc(size_t);
void *__real_calloc(size_t, size_t);
void *__real_realloc(void *, size_t);
void __real_free(void *);
void *__wrap_malloc(size_t n) {
  if (g_counting) g_calls = g_calls + 1;
  return __real_malloc(n);
}
void *__wrap_calloc(size_t n, size_t s) {
  if (g_counting) g_calls = g_calls + 1;
  return __real_calloc(n, s);
}
void *__wrap_realloc(void *p, size_t n) {
  if (g_counting) g_calls = g_calls + 1;
  return __real_realloc(p, n);
}
void __wrap_free(void *p) {
  if (g_counting) g_calls = g_calls + 1;
  __real_free(p);
}
}

TEST(InekfAllocTest, CounterSeesAHeapCallFromThisBinary) {
  g_calls = 0;
  g_counting = true;
  void *volatile p = std::malloc(16);
  std::free(p);
  g_counting = false;
  EXPECT_EQ(g_calls, 2);  // proves the wrap is live, so a 0 below means something
}

TEST(InekfAllocTest, HundredThousandTicksMakeNoHeapCalls) {
  const int n = 100000;
  synth::Noise noise;
  noise.gyro = 0.002;
  noise.accel = 0.02;
  noise.fk = 0.002;
  synth::Walker w(1e-3, noise, 3);
  std::vector<synth::Tick> ticks(n);  // inputs prepared before counting starts
  for (int k = 0; k < n; ++k) {
    ticks[k] = w.next();
    if (k % 997 == 0) ticks[k].imu.gyro[0] = std::numeric_limits<double>::quiet_NaN();
    if (k % 1009 == 0) ticks[k].imu.accel[2] = 1e5;
  }
  static rtc_inekf f;
  rtc_inekf_params prm;
  rtc_inekf_params_default(&prm);
  ASSERT_EQ(rtc_inekf_init(&f, &prm), 0);
  rtc_inekf_contact det;
  rtc_inekf_contact_params cp;
  rtc_inekf_contact_params_default(&cp);
  ASSERT_EQ(rtc_inekf_contact_init(&det, &cp), 0);
  rtc_inekf_kinvel base;
  rtc_inekf_kinvel_params kp;
  rtc_inekf_kinvel_params_default(&kp);
  ASSERT_EQ(rtc_inekf_kinvel_init(&base, &kp), 0);
  g_calls = 0;
  g_counting = true;
  for (int k = 0; k < n; ++k) {
    const synth::Tick &t = ticks[k];
    const double fz[2] = {t.contact[0] ? 300.0 : 0.0, t.contact[1] ? 300.0 : 0.0};
    int c[2];
    rtc_inekf_contact_step(&det, fz, c);
    rtc_inekf_step(&f, &t.imu, c, t.fk, t.fk_cov, 1e-3);
    rtc_inekf_kinvel_step(&base, f.R, t.imu.gyro, c, t.fk, t.fk_vel, 1e-3);
  }
  g_counting = false;
  EXPECT_EQ(g_calls, 0);
  EXPECT_GT(f.counts.touchdowns, 200u);  // the run exercised contact switches
  EXPECT_GT(f.counts.nonfinite, 50u);
  EXPECT_GT(f.counts.saturated, 50u);
}
