#pragma once

#include <string>

namespace socnav {

/// The commit the binary was built from (git describe --always --dirty; "unknown" outside
/// a git checkout).
const char* git_commit();

/// "socnav VERSION (git COMMIT)": what data sets, checkpoints, summaries and reports record.
std::string software_version();

}  // namespace socnav
