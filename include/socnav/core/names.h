#pragma once
/// @file
/// Names that become file and folder names: a scenario's, a policy's, a platform's.

#include <string>

namespace socnav {

/// Why `name` cannot be part of a path socnav writes or reads, or "" when it can: a letter
/// or digit first, then letters, digits, '_', '.' and '-', 64 characters at most. This
/// keeps out "..", '/', NUL and every other way of leaving an output folder.
std::string path_name_problem(const std::string& name);

/// `folder`/`relative` after checking, lexically, that it stays inside `folder`; throws
/// socnav::Error naming both otherwise. For paths made from names that a file supplied.
std::string path_inside(const std::string& folder, const std::string& relative);

}  // namespace socnav
