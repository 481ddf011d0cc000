#include "summary.hpp"

#include <cstdio>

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

std::string write_summary_json(const std::string& path, const Summary& s) {
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) return "cannot write '" + tmp + "'";
  const Counters& c = s.c;
  std::fprintf(f,
               "{\n  \"mode\": \"%s\",\n  \"result\": \"%s\",\n  \"sim_time\": %.6f,\n"
               "  \"wall_s\": %.6f,\n  \"step_s\": %.6f,\n  \"publish_s\": %.6f,\n"
               "  \"wait_s\": %.6f,\n  \"realtime_factor\": %.4f,\n  \"steps\": %lld,\n"
               "  \"cmds_ok\": %lld,\n  \"rejected_decode\": %lld,\n"
               "  \"rejected_nonfinite\": %lld,\n  \"rejected_stale\": %lld,\n"
               "  \"rejected_implausible\": %lld,\n  \"rejected_duplicate\": %lld,\n"
               "  \"rejected_time\": %lld,\n  \"mujoco_warnings\": %lld,\n"
               "  \"mujoco_warning\": [%lld, %lld, %lld, %lld, %lld, %lld, %lld, %lld],\n"
               "  \"damping_fallbacks\": %lld,\n  \"cmd_timeouts\": %lld,\n"
               "  \"state_resends\": %lld,\n  \"late_wakeups\": %lld,\n"
               "  \"vel_limit_clips\": %lld,\n"
               "  \"video_frames\": %lld,\n  \"torso_z0\": %.6f,\n  \"min_torso_z\": %.6f,\n"
               "  \"max_torso_z\": %.6f,\n  \"final_torso_z\": %.6f\n}\n",
               s.mode.c_str(), json_escape(s.result).c_str(), s.sim_time, s.wall_s, s.step_s,
               s.publish_s, s.wait_s, s.rtf,
               c.steps, c.cmds_ok, c.rejected_decode, c.rejected_nonfinite, c.rejected_stale,
               c.rejected_implausible, c.rejected_duplicate, c.rejected_time, c.mujoco_warnings,
               c.mujoco_warning[0], c.mujoco_warning[1], c.mujoco_warning[2], c.mujoco_warning[3],
               c.mujoco_warning[4], c.mujoco_warning[5], c.mujoco_warning[6], c.mujoco_warning[7],
               c.damping_fallbacks, c.cmd_timeouts, c.state_resends, c.late_wakeups, c.vel_limit_clips,
               c.video_frames, s.torso_z0, s.min_torso_z, s.max_torso_z, s.final_torso_z);
  const bool ok = std::fflush(f) == 0 && !std::ferror(f);
  if (std::fclose(f) != 0 || !ok) return "cannot write '" + tmp + "'";
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return "cannot rename to '" + path + "'";
  return "";
}

}  // namespace simb
