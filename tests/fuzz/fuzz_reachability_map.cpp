// libFuzzer harness: continuum::ReachabilityMap::load (the --reach-cache file), 25 cm grid (small
// files).
#include "continuum/workspace/reachability.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const continuum::ArmModel arm;
  static const continuum::WorkspaceGrid grid(0.25);
  const std::vector<std::uint8_t> bytes = continuum_fuzz::withChecksumFixed(data, size);
  return continuum_fuzz::readAccepting(bytes.data(), bytes.size(), [](const std::string& file) {
    const continuum::ReachabilityMap map = continuum::ReachabilityMap::load(file, arm, grid);
    std::size_t reachable = 0;
    const continuum::CubeBox box = map.bounds();
    for (std::size_t n = 0; n < box.size(); ++n) reachable += map.reachable(box.fromLinear(n));
    if (reachable != map.reachableCubeCount()) std::abort();
    (void)map.relativeRedundancy(box.lo);
  });
}
