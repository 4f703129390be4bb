/// @file arm_handle.hpp
/// The Python `ArmModel`: an immutable continuum::ArmModel shared with every call that uses it,
/// and the reachability maps and BF tables built for it, kept so that a second plan_trace on
/// the same arm does not rebuild them. Thread-safe: two Python threads may plan with one arm
/// (the GIL is released while a map is built; the second caller waits for the first build).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>

#include "continuum/model/arm_model.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/workspace/reachability.hpp"

namespace continuum_py {

/// How a reachability map or BF table is made: cube size [m], samples, cache file ("" none).
using PrecomputedKey = std::tuple<double, std::uint64_t, std::string>;

class ArmHandle {
 public:
  explicit ArmHandle(const continuum::ArmParameters& parameters = {});

  const continuum::ArmModel& model() const { return *model_; }

  /// The reachability map for @p key (built with @p threads, or loaded from / saved to the
  /// key's file); @p warning receives a cache file's "rebuilt and replaced" warning.
  std::shared_ptr<const continuum::ReachabilityMap> reachability(const PrecomputedKey& key,
                                                                 int threads,
                                                                 std::string* warning) const;
  /// The BF table for @p key (samples per coordinate), built or loaded the same way.
  std::shared_ptr<const continuum::LookupTable> lookupTable(const PrecomputedKey& key, int threads,
                                                            std::string* warning) const;

 private:
  std::shared_ptr<const continuum::ArmModel> model_;
  struct Cache {
    std::mutex mutex;
    std::map<PrecomputedKey, std::shared_ptr<const continuum::ReachabilityMap>> maps;
    std::map<PrecomputedKey, std::shared_ptr<const continuum::LookupTable>> tables;
  };
  std::shared_ptr<Cache> cache_;
};

}  // namespace continuum_py
