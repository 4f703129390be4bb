// The layered stage of one planTrace call: cube path -> layers -> motion-checked layered
// search, with cube repairs (a cube whose layer cannot be used is banned and the cube path
// re-planned around it). Private to planning/.
#pragma once

#include <atomic>
#include <cstdint>
#include <set>
#include <string>

#include "continuum/model/arm_model.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/planning/planner.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/planning/tracing_tube.hpp"
#include "continuum/workspace/cube_path.hpp"
#include "continuum/workspace/reachability.hpp"
#include "continuum/workspace/workspace_grid.hpp"

namespace continuum {
namespace detail {

/// "layer k (cube centre (x, y, z) m)" of @p path.
std::string describeLayer(const CubePath& path, std::size_t k);

/// Marks @p result and its plan as planned (outcome Planned, no reason).
void markPlanned(TraceResult& result);

/// The tracing tube enforced in the layered search and its counts (null tube: none).
struct TubeCounts {
  const TracingTube* tube = nullptr;
  const std::atomic<std::uint64_t>* checks = nullptr;
  const std::atomic<std::uint64_t>* rejections = nullptr;
};

/// The cube graph of one call (its grid, grown obstacles, classifier and banned cubes) and
/// the layered stage over it. Inputs are checked (planTrace's checkRequest) before it is made;
/// it is used in place (the classifier points into it).
class LayeredStage {
 public:
  /// The graph of @p request for @p settings: the IK planners' cubes from @p reach, BF's from
  /// @p table. All must outlive it.
  LayeredStage(const ArmModel& arm, const TraceRequest& request, const PlanSettings& settings,
               const ReachabilityMap* reach, const LookupTable* table);
  LayeredStage(const LayeredStage&) = delete;
  LayeredStage& operator=(const LayeredStage&) = delete;

  /// Cube path, layers (valid by @p valid) and search under @p layered; on a failed layer the
  /// cube is banned and the cube path re-planned, at most @p max_repairs times. Writes the
  /// cube path, plan, diagnostics, cube repairs and cube-path time of @p result.
  void run(const PlannerOptions& layered, const Validity& valid, int max_repairs,
           const TubeCounts& tube, TraceResult& result);

 private:
  void noCubePath(const CubePath& cube_path, const std::string& first_failure,
                  const PlanDiagnostics& first_diagnostics, TraceResult& result) const;
  bool repairNext(const PlannerOptions& layered, int max_repairs, TraceResult& result) const;

  const ArmModel& arm_;
  const TraceRequest& request_;
  const PlanSettings& settings_;
  const WorkspaceGrid grid_;
  const CubeObstacles cube_obstacles_;
  std::set<CubeIndex> banned_;
  CubePathOptions path_options_;
  CubeClassifier classify_;
};

}  // namespace detail
}  // namespace continuum
