// Atomic replacement of a file: a temporary file in the same folder, fsync, rename, then
// fsync of the folder, so that after a crash or power loss the path holds either the old
// content or the new, complete one. The one implementation for the project's C++ writers:
// the gait-library header, offline_opt's outputs, sim_bridge's summary and video, and
// gait_video's figures (library cosmos_atomic_write).
#pragma once

#include <string>

namespace cosmos {

// Writes content to path. Every step is checked (open, write, fsync, close, rename, the
// folder's fsync); on a failure before the rename the temporary file is removed and path
// is left as it was. Returns "" or a one-line error naming the step.
std::string write_file_atomic(const std::string& path, const std::string& content);

// Makes tmp, a complete file that another writer (a child process) has closed, the new
// content of path: fsync of tmp, rename, fsync of the folder. tmp must be in path's
// folder (rename does not cross file systems). On a failure before the rename tmp is
// removed and path is left as it was. Returns "" or a one-line error naming the step.
std::string commit_file_atomic(const std::string& tmp, const std::string& path);

}  // namespace cosmos
