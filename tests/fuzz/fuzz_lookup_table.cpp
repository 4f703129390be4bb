// libFuzzer harness: continuum::LookupTable::load (the BF table cache file). A table it accepts
// must be consistent: every index in range, every cube found again by its coordinates, the
// cubes' spans covering every configuration once.
#include "continuum/planning/lookup_table.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const continuum::ArmModel arm;
  const std::vector<std::uint8_t> bytes = continuum_fuzz::withChecksumFixed(data, size);
  return continuum_fuzz::readAccepting(bytes.data(), bytes.size(), [](const std::string& file) {
    const continuum::LookupTable t = continuum::LookupTable::load(file, arm);
    std::uint64_t total = 0;
    for (std::size_t c = 0; c < t.cubeCount(); ++c) {
      const continuum::IndexSpan span = t.configurationsOfCube(c);
      total += span.size;
      for (std::uint32_t i : span) {
        if (i >= t.configurationCount()) std::abort();
        (void)t.configuration(i);
      }
      if (t.configurationsIn(t.cube(c)).size != span.size) std::abort();
    }
    if (total != t.configurationCount()) std::abort();
  });
}
