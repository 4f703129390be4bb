#include "arm_handle.hpp"

#include "continuum/workspace/workspace_grid.hpp"

namespace continuum_py {

ArmHandle::ArmHandle(const continuum::ArmParameters& parameters)
    : model_(std::make_shared<const continuum::ArmModel>(parameters)),
      cache_(std::make_shared<Cache>()) {}

std::shared_ptr<const continuum::ReachabilityMap> ArmHandle::reachability(
    const PrecomputedKey& key, int threads, std::string* warning) const {
  std::lock_guard<std::mutex> lock(cache_->mutex);
  auto& slot = cache_->maps[key];
  if (!slot) {
    continuum::ReachabilityOptions options;
    options.samples = std::get<1>(key);
    options.threads = threads;
    slot =
        std::make_shared<const continuum::ReachabilityMap>(continuum::ReachabilityMap::loadOrBuild(
            std::get<2>(key), *model_, continuum::WorkspaceGrid(std::get<0>(key)), options,
            warning));
  }
  return slot;
}

std::shared_ptr<const continuum::LookupTable> ArmHandle::lookupTable(const PrecomputedKey& key,
                                                                     int threads,
                                                                     std::string* warning) const {
  std::lock_guard<std::mutex> lock(cache_->mutex);
  auto& slot = cache_->tables[key];
  if (!slot) {
    slot = std::make_shared<const continuum::LookupTable>(continuum::loadOrBuildLookupTable(
        std::get<2>(key), *model_, static_cast<int>(std::get<1>(key)), std::get<0>(key), threads,
        nullptr, warning, true));
  }
  return slot;
}

}  // namespace continuum_py
