#include "socnav/core/error.h"

#include <cctype>
#include <cstdio>

namespace socnav {

std::string printable_message(const std::string& message) {
  std::string out;
  out.reserve(message.size());
  for (const char c : message) {
    const auto byte = static_cast<unsigned char>(c);
    if (std::iscntrl(byte) && c != '\n' && c != '\t') {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", unsigned(byte));
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace socnav
