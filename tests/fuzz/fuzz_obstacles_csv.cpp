// libFuzzer harness: continuum::readObstaclesCsv on arbitrary bytes.
#include "continuum/io/target_files.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return continuum_fuzz::readAccepting(data, size, [](const std::string& file) {
    for (const auto& s : continuum::readObstaclesCsv(file)) {
      if (!s.centre_m.allFinite() || !(s.radius_m > 0.0) || !std::isfinite(s.radius_m)) {
        std::abort();  // documented: finite centres, positive finite radii
      }
    }
  });
}
