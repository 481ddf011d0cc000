// Atomic replacement of a file: a temporary file in the same folder, fsync, rename, then
// fsync of the folder, so that after a crash or power loss the path holds either the old
// content or the new, complete one. Used by the gait-library header writer and offline_opt.
#pragma once

#include <string>

namespace cosmos {

// Writes content to path. Every step is checked (open, write, fsync, close, rename, the
// folder's fsync); on a failure before the rename the temporary file is removed and path
// is left as it was. Returns "" or a one-line error naming the step.
std::string write_file_atomic(const std::string& path, const std::string& content);

}  // namespace cosmos
