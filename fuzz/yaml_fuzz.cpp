// libFuzzer target: any bytes as a config (ConfigNode::parse), then as each kind that is
// parsed from a node (scenario, platform). Refusing with socnav::Error is fine; any other
// exception, a crash, a leak or undefined behaviour is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "socnav/core/config.h"
#include "socnav/core/error.h"
#include "socnav/sim/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const socnav::ConfigNode root = socnav::ConfigNode::parse(text, "fuzz.yaml");
    try {
      socnav::sim::parse_scenario(root);
    } catch (const socnav::Error&) {
    }
    socnav::sim::parse_platform(root);
  } catch (const socnav::Error&) {
  }
  return 0;
}
