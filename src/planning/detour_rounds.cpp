#include "planning/detour_rounds.hpp"

#include <chrono>
#include <numeric>
#include <utility>

#include "common/parallel.hpp"
#include "continuum/common/random.hpp"
#include "continuum/planning/goal_shortcut.hpp"

namespace continuum {
namespace detail {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

DetourResult searchFromStart(const DetourContext& context, const std::vector<Configuration>& goals,
                             const std::vector<Configuration>& initial, bool first_only,
                             int max_checks, std::uint64_t seed, const StopCondition& stop) {
  DetourOptions o;
  o.time = timeMetricOf(context.arm, context.planner);
  o.goal.tolerance_m = 0.5 * context.request.goal_tolerance_m;
  o.sample_goal_configurations = context.request.goal_configurations.empty();
  o.max_checks = max_checks;
  o.stop_at_first = first_only;
  o.seed = seed;
  o.should_stop = stop;
  return searchDetours(context.arm, *context.planner.start, context.request.waypoints_m.back(),
                       goals, initial, context.valid, context.motion_valid, o);
}

DetourRounds::DetourRounds(const DetourContext& context, const std::vector<Configuration>& goals,
                           StopCondition stop, bool anytime, PathReporter& reporter,
                           DetourTally& tally)
    : context_(context),
      goals_(goals),
      stop_(std::move(stop)),
      anytime_(anytime),
      reporter_(reporter),
      tally_(tally) {}

std::vector<Configuration> DetourRounds::run(const std::vector<Configuration>& initial,
                                             double& cost, int first_round, int last_round) {
  MotionCounts counts;
  const MotionValidity counted = countedMotions(context_.motion_valid, counts);
  ShortcutOptions so;
  so.time = timeMetricOf(context_.arm, context_.planner);
  so.length_limit_m = context_.arm.lengthLimit();
  so.alternative_ends = goals_;  // goal configurations: any may end the path
  so.should_stop = stop_;
  std::vector<Configuration> current;
  const int rounds = last_round >= 0
                         ? last_round
                         : (anytime_ ? context_.settings.anytime.max_rounds : kImprovingRounds);
  for (int round = first_round; round < rounds; ++round) {
    if (so.should_stop && so.should_stop()) break;
    const auto detour_started = std::chrono::steady_clock::now();
    const DetourResult better = search(current.empty() ? initial : current, round);
    tally_.detour_time_s += secondsSince(detour_started);
    if (!better.found) break;
    const auto shortcut_started = std::chrono::steady_clock::now();
    std::vector<Configuration> finished;
    // Anytime rounds shortcut with fresh random draws; the first two as always.
    so.seed = round < kImprovingRounds
                  ? context_.planner.seed
                  : childSeed(context_.planner.seed, 0x5C00 + static_cast<unsigned>(round));
    const double finished_cost = finish(better.path, counted, so, finished);
    tally_.shortcut_time_s += secondsSince(shortcut_started);
    const bool shorter = finished_cost < better.cost_s;
    const double c = shorter ? finished_cost : better.cost_s;
    if (!(c < cost - 1e-9)) {  // no progress
      if (anytime_) continue;
      break;
    }
    current = shorter ? std::move(finished) : better.path;
    cost = c;
    reporter_.report(current, cost);
    if (!context_.motion_valid) break;  // free space: the straight motion is final
  }
  tally_.checks += static_cast<int>(counts.checked.load());
  return current;
}

// One round's detour search from @p from. Anytime rounds run one search per detour thread
// (each with its own seed; the fastest path wins, the first on a tie); else one search.
DetourResult DetourRounds::search(const std::vector<Configuration>& from, int round) {
  const int checks = context_.settings.refinement.detour_checks / kImprovingRounds;
  const bool parallel = anytime_ && context_.thread_safe;
  const int searches = parallel ? resolveThreads(context_.settings.anytime.threads) : 1;
  std::vector<DetourResult> found(static_cast<std::size_t>(searches));
  parallelFor(found.size(), searches, [&](std::size_t i) {
    const unsigned tag = 0xD2 + static_cast<unsigned>(round) + 0x100 * static_cast<unsigned>(i);
    found[i] = searchFromStart(context_, goals_, from, false, checks,
                               childSeed(context_.planner.seed, tag), stop_);
  });
  std::size_t best = 0;
  for (std::size_t i = 0; i < found.size(); ++i) {
    tally_.checks += found[i].checks;
    if (found[i].found && (!found[best].found || found[i].cost_s < found[best].cost_s)) best = i;
  }
  return std::move(found[best]);
}

// Shortcuts a detour path into @p out and returns its cost. With a free end (no given goal
// configurations) and goal_jumps > 0 through shortcutToGoal: also the jumps from its vertices
// to their own time-optimal goal configurations (goal configuration searches stop-aware).
double DetourRounds::finish(const std::vector<Configuration>& path, const MotionValidity& counted,
                            const ShortcutOptions& so, std::vector<Configuration>& out) const {
  const TraceRequest& request = context_.request;
  if (!request.goal_configurations.empty() || context_.settings.refinement.goal_jumps <= 0) {
    ShortcutResult r = shortcutPath(path, counted, so);
    out = std::move(r.path);
    return r.cost_after_s;
  }
  GoalShortcutOptions go;
  go.shortcut = so;
  go.goal.tolerance_m = 0.5 * request.goal_tolerance_m;
  go.goal.v_th_mps = so.time.v_th_mps;
  go.goal.seed = context_.planner.seed;
  go.max_goal_jumps = context_.settings.refinement.goal_jumps;
  go.goal.should_stop = context_.planner.should_stop;
  const Validity valid = stopAware(context_.valid, context_.planner.should_stop);
  GoalShortcutResult r =
      shortcutToGoal(context_.arm, path, request.waypoints_m.back(), valid, counted, go);
  if (!r.reaches_goal) {  // cannot happen for a detour path (it ends within the tolerance)
    out = path;
    const std::vector<double> t = pathStepTimes(path, so.time);
    return std::accumulate(t.begin(), t.end(), 0.0);
  }
  out = std::move(r.path);
  return r.cost_after_s;
}

}  // namespace detail
}  // namespace continuum
