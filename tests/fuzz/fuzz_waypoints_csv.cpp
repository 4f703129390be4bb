// libFuzzer harness: continuum::readWaypointsCsv on arbitrary bytes.
#include <cmath>

#include "continuum/io/target_files.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return continuum_fuzz::readAccepting(data, size, [](const std::string& file) {
    const auto points = continuum::readWaypointsCsv(file);
    if (points.empty()) std::abort();  // documented: at least one row
    for (const auto& p : points) {
      if (!p.allFinite()) std::abort();  // documented: finite values only
    }
  });
}
