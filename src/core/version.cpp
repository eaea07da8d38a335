#include "socnav/core/version.h"

namespace socnav {

std::string software_version() { return std::string("socnav ") + SOCNAV_VERSION + " (git " + git_commit() + ")"; }

}  // namespace socnav
