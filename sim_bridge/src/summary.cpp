#include "summary.hpp"

#include <cstdarg>
#include <cstdio>
#include <vector>

#include "atomic_write.hpp"

namespace simb {

std::string summary_line(const Summary& s) {
  char b[512];
  std::snprintf(b, sizeof b,
                "sim_bridge: %s sim_time=%.3f s steps=%lld cmds_ok=%lld rejected=%lld "
                "(decode %lld, nonfinite %lld, implausible %lld, stale %lld, duplicate %lld, "
                "time %lld) damping=%lld mujoco_warnings=%lld rtf=%.2f "
                "min_torso_z=%.4f m result=%s",
                s.mode.c_str(), s.sim_time, s.c.steps, s.c.cmds_ok,
                s.c.rejected_decode + s.c.rejected_nonfinite + s.c.rejected_implausible +
                    s.c.rejected_stale + s.c.rejected_duplicate + s.c.rejected_time,
                s.c.rejected_decode, s.c.rejected_nonfinite, s.c.rejected_implausible,
                s.c.rejected_stale, s.c.rejected_duplicate, s.c.rejected_time,
                s.c.damping_fallbacks, s.c.mujoco_warnings, s.rtf, s.min_torso_z, s.result.c_str());
  return b;
}

static std::string json_escape(const std::string& in) {
  std::string out;
  for (char ch : in) {
    if (ch == '"' || ch == '\\') out += '\\';
    if (static_cast<unsigned char>(ch) >= 0x20) out += ch;
  }
  return out;
}

// printf into a string of any length (the result text is not bounded); "" if fmt fails.
__attribute__((format(printf, 1, 2))) static std::string format(const char* fmt, ...) {
  va_list ap, again;
  va_start(ap, fmt);
  va_copy(again, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, ap);
  va_end(ap);
  std::vector<char> b(n < 0 ? 1 : static_cast<size_t>(n) + 1);
  if (n >= 0) std::vsnprintf(b.data(), b.size(), fmt, again);
  va_end(again);
  return n < 0 ? std::string() : std::string(b.data(), static_cast<size_t>(n));
}

std::string write_summary_json(const std::string& path, const Summary& s) {
  const Counters& c = s.c;
  const std::string text = format(
               "{\n  \"mode\": \"%s\",\n  \"result\": \"%s\",\n  \"sim_time\": %.6f,\n"
               "  \"wall_s\": %.6f,\n  \"step_s\": %.6f,\n  \"publish_s\": %.6f,\n"
               "  \"wait_s\": %.6f,\n  \"realtime_factor\": %.4f,\n  \"steps\": %lld,\n"
               "  \"cmds_ok\": %lld,\n  \"rejected_decode\": %lld,\n"
               "  \"rejected_nonfinite\": %lld,\n  \"rejected_stale\": %lld,\n"
               "  \"rejected_implausible\": %lld,\n  \"rejected_duplicate\": %lld,\n"
               "  \"rejected_time\": %lld,\n  \"mujoco_warnings\": %lld,\n"
               "  \"mujoco_warning\": [%lld, %lld, %lld, %lld, %lld, %lld, %lld, %lld],\n"
               "  \"damping_fallbacks\": %lld,\n  \"cmd_timeouts\": %lld,\n"
               "  \"state_resends\": %lld,\n  \"late_wakeups\": %lld,\n  \"short_windows\": %lld,\n"
               "  \"vel_limit_clips\": %lld,\n"
               "  \"video_frames\": %lld,\n  \"torso_z0\": %.6f,\n  \"min_torso_z\": %.6f,\n"
               "  \"max_torso_z\": %.6f,\n  \"final_torso_z\": %.6f\n}\n",
               s.mode.c_str(), json_escape(s.result).c_str(), s.sim_time, s.wall_s, s.step_s,
               s.publish_s, s.wait_s, s.rtf,
               c.steps, c.cmds_ok, c.rejected_decode, c.rejected_nonfinite, c.rejected_stale,
               c.rejected_implausible, c.rejected_duplicate, c.rejected_time, c.mujoco_warnings,
               c.mujoco_warning[0], c.mujoco_warning[1], c.mujoco_warning[2], c.mujoco_warning[3],
               c.mujoco_warning[4], c.mujoco_warning[5], c.mujoco_warning[6], c.mujoco_warning[7],
               c.damping_fallbacks, c.cmd_timeouts, c.state_resends, c.late_wakeups, c.short_windows,
               c.vel_limit_clips,
               c.video_frames, s.torso_z0, s.min_torso_z, s.max_torso_z, s.final_torso_z);
  if (text.empty()) return "cannot format the summary for '" + path + "'";
  return cosmos::write_file_atomic(path, text);
}

}  // namespace simb
