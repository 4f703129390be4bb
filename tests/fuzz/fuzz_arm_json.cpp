// libFuzzer harness: continuum::loadArmParameters (the --arm JSON file); parameters the loader
// accepts must be accepted by ArmModel too.
#include "continuum/model/arm_model.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return continuum_fuzz::readAccepting(data, size, [](const std::string& file) {
    const continuum::ArmParameters p = continuum::loadArmParameters(file);
    try {
      const continuum::ArmModel arm(p);
      (void)arm;
    } catch (const continuum::InputError&) {
      std::abort();  // the loader accepted parameters the model refuses
    }
  });
}
