/* Latched fault bits (controller_telemetry_t.faults). Cleared only by a RESET request. */
#ifndef RTC_FAULTS_H
#define RTC_FAULTS_H
#define RTC_FAULT_STALE_SENSOR 0x01u /* sensor older than rtc_params.stale_us -> damping */
#define RTC_FAULT_NONFINITE    0x02u /* NaN/inf in sensors or request -> damping */
#define RTC_FAULT_JOINT_LIMIT  0x04u /* joint beyond its range + margin -> damping */
#define RTC_FAULT_TORQUE_LIMIT 0x08u /* torque saturated too long -> damping */
#define RTC_FAULT_TILT         0x10u /* torso tilt beyond tilt_estop -> e-stop */
#define RTC_FAULT_ESTOP        0x20u /* e-stop requested */
#define RTC_FAULT_BAD_REQUEST  0x40u /* unknown mode requested (ignored) */
#endif
