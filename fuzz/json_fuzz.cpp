// libFuzzer target: any bytes as a pipeline log or an evaluation summary.
#include <cstddef>
#include <cstdint>
#include <string>

#include "socnav/core/error.h"
#include "socnav/core/json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    socnav::parse_json(std::string(reinterpret_cast<const char*>(data), size), "stages.json", "pipeline log");
  } catch (const socnav::Error&) {
  }
  return 0;
}
