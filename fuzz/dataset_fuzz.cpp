// libFuzzer target: any bytes as an expert data set (HDF5 reads files, so each input is
// written to one in /dev/shm first), opened and read whole as training reads it.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "socnav/core/error.h"
#include "socnav/data/dataset.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/dev/shm/socnav_dataset_fuzz_" + std::to_string(getpid()) + ".h5";
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  try {
    const socnav::data::DatasetReader reader(path);
    std::vector<socnav::data::Sample> pairs;
    reader.read_range(0, reader.size() < 64 ? reader.size() : 64, pairs);
  } catch (const socnav::Error&) {
  }
  return 0;
}
