// libFuzzer target: any bytes as a policy file's or a checkpoint's container, the part
// that stands between the file and LibTorch's reader.
#include <cstddef>
#include <cstdint>
#include <string>

#include "socnav/core/error.h"
#include "socnav/core/sectioned_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file(reinterpret_cast<const char*>(data), size);
  for (const socnav::SectionedFileKind& kind :
       {socnav::SectionedFileKind{"socnav-policy", 1, {"meta", "weights"}, "policy file", "not one", "again"},
        socnav::SectionedFileKind{"socnav-checkpoint", 1, {"kind", "archive"}, "checkpoint", "not one", "again"}}) {
    try {
      socnav::read_sectioned_file(file, kind, "fuzz");
    } catch (const socnav::Error&) {
    }
  }
  return 0;
}
