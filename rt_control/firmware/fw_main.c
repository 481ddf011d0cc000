/* Bare-metal Cortex-M7 image of rtc_core: proves the core links with newlib and no
 * allocator or stdio. A real board would run rtc_step from a 1 kHz timer interrupt with
 * sensor packets from its drivers; here a fixed standing packet stands in for them. */
#include <stdint.h>

#include "rtc/rtc.h"
#include "rtc_gaitlib.h"
#include "rtc_velest.h"
static rtc_velest g_est;

extern uint32_t _estack, _sidata, _sdata, _edata, _sbss, _ebss;
void Reset_Handler(void);
void Default_Handler(void);
int main(void);

__attribute__((section(".isr_vector"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&_estack), Reset_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, 0, 0, 0, 0, Default_Handler,
    Default_Handler, 0, Default_Handler, Default_Handler};

void Default_Handler(void) {
  for (;;) {
  }
}

void Reset_Handler(void) {
  uint32_t *src = &_sidata, *dst = &_sdata;
  while (dst < &_edata) *dst++ = *src++;
  for (dst = &_sbss; dst < &_ebss; ++dst) *dst = 0;
  /* Enable the FPU (CP10, CP11 full access) before any floating point. */
  *(volatile uint32_t *)0xE000ED88 |= (0xFu << 20);
  __asm volatile("dsb\n isb");
  main();
  Default_Handler();
}

static rtc_controller g_ctl;
static rtc_sensors g_sens;
static rtc_output g_out;
volatile double g_sink;

int main(void) {
  rtc_params p;
  rtc_params_default(&p);
  const rtc_robot_params *rp = rtc_robot();
  if (rtc_init(&g_ctl, rp, rtc_gaitlib_default(), &p) != 0) return 1;
  if (rtc_velest_init(&g_est, rp) != 0) return 1;
  for (int l = 0; l < 2; ++l)
    for (int k = 0; k < 3; ++k) g_sens.q[5 * l + 2 + k] = rp->stand_sagittal[k];
  g_sens.imu_quat[0] = 1;
  g_sens.ankle_force[0][2] = g_sens.ankle_force[1][2] = -130;
  rtc_request req = {RTC_MODE_STAND, 0.0, 0.0};
  for (int64_t t = 0;; t += 1000) {
    g_sens.t_us = t;
    g_sens.imu_accel[2] = 9.81;
    rtc_velest_step(&g_est, &g_sens, t, g_sens.v_world);
    rtc_step(&g_ctl, &req, &g_sens, t, &g_out);
    g_sink = g_out.tau_ff[3];
  }
}
