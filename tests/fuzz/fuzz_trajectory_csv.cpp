// libFuzzer harness: continuum::readTimedPathCsv (the trajectory files of trace / validate).
#include "continuum/model/feasible_set.hpp"
#include "continuum/planning/timed_path.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const continuum::ArmModel arm;
  return continuum_fuzz::readAccepting(data, size, [](const std::string& file) {
    const continuum::TimedPath path = continuum::readTimedPathCsv(file, arm);
    if (path.size() < 2 || path.time_s.front() != 0.0) std::abort();
    for (std::size_t k = 0; k < path.size(); ++k) {
      if (k > 0 && !(path.time_s[k] > path.time_s[k - 1])) std::abort();
      if (!continuum::isFeasible(path.q[k], arm.lengthLimit(), 1e-9)) std::abort();
    }
  });
}
