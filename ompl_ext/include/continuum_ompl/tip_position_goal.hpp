/// @file tip_position_goal.hpp
/// A workspace goal: the arm's tip within a tolerance of a target point.
#pragma once

#include <atomic>
#include <cstdint>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum_ompl {

/// Goal region {q : |tip(q) - target| <= tolerance} over a LengthStateSpace, sampleable so
/// that RRTConnect, PRM and the Benchmark's path simplification can use it.
///
/// distanceGoal(q) = |tip(q) - target| [m]; threshold = tolerance [m].
///
/// sampleGoal runs continuum::solveIk (IK tolerance = ikToleranceFraction() * tolerance) from
/// random feasible starts and returns a state only if it truly satisfies the goal AND is valid
/// for the space information (validity checker and bounds). After attemptsPerSample() failed
/// solves it writes a state outside the feasible set instead (OMPL's PlannerInputStates and
/// the planners reject it, since it fails satisfiesBounds/isValid), never a state that would
/// be wrongly trusted.
///
/// Randomness: the k-th call of sampleGoal (k counted from construction or the last
/// resetSampling()) uses the child stream childSeed(seed, k); the sample sequence is fixed by
/// the seed and the call order.
///
/// Thread-safety: thread-safe. The call counter is atomic, IK is pure, and the validity
/// checker must be thread-safe (ContinuumValidityChecker is). RRTConnect/PRM may call
/// sampleGoal from other threads.
class TipPositionGoal : public ompl::base::GoalSampleableRegion {
 public:
  /// @p target_m [m] (finite), @p tolerance_m [m] (> 0), @p seed for the IK starts. The space
  /// must be a LengthStateSpace. Throws continuum::InputError otherwise.
  TipPositionGoal(const ompl::base::SpaceInformationPtr& si, const continuum::Vector3& target_m,
                  double tolerance_m, std::uint64_t seed = 1);

  /// |tip(q) - target| [m].
  double distanceGoal(const ompl::base::State* state) const override;

  /// Writes a valid state whose tip is within the tolerance, or (after attemptsPerSample()
  /// failed IK solves) an infeasible marker state; see the class comment.
  void sampleGoal(ompl::base::State* state) const override;

  /// The cap on goal samples a planner may draw (setMaxSampleCount; default 100000), 0 once
  /// markUnreachable() was called.
  unsigned int maxSampleCount() const override;

  /// Draws up to @p attempts IK solves (child streams of the seed, independent of
  /// sampleGoal's) and returns true when one gives a valid goal state; otherwise marks the
  /// goal unreachable (canSample() becomes false) and returns false.
  bool probe(int attempts = 50);

  /// Marks the goal as one that cannot be sampled (maxSampleCount() = 0).
  void markUnreachable() { unreachable_ = true; }

  /// Restarts the sample sequence (call number k = 0 again) and clears markUnreachable.
  void resetSampling();
  /// Sets a new seed and restarts the sample sequence (e.g. one seed per benchmark run).
  void reseed(std::uint64_t seed) {
    seed_ = seed;
    resetSampling();
  }
  std::uint64_t seed() const { return seed_; }

  const continuum::Vector3& target() const { return target_m_; }
  double tolerance() const { return threshold_; }
  const continuum::ArmModel& arm() const { return arm_; }

  void setMaxSampleCount(unsigned int count) { max_sample_count_ = count; }
  void setAttemptsPerSample(int attempts);
  int attemptsPerSample() const { return attempts_per_sample_; }
  /// Fraction of the tolerance IK is asked to reach, in (0, 1] (default 0.5).
  void setIkToleranceFraction(double fraction);
  double ikToleranceFraction() const { return ik_tolerance_fraction_; }

  /// Number of sampleGoal calls so far and how many of them returned a goal state.
  std::uint64_t sampleCalls() const { return calls_.load(); }
  std::uint64_t samplesReturned() const { return returned_.load(); }

 private:
  /// One attempt from the stream @p seed; true and @p state filled when it gives a goal state.
  bool tryIk(std::uint64_t seed, ompl::base::State* state) const;

  continuum::ArmModel arm_;
  continuum::Vector3 target_m_;
  std::uint64_t seed_;
  unsigned int max_sample_count_ = 100000;
  int attempts_per_sample_ = 20;
  double ik_tolerance_fraction_ = 0.5;
  bool unreachable_ = false;
  mutable std::atomic<std::uint64_t> calls_{0};
  mutable std::atomic<std::uint64_t> returned_{0};
};

}  // namespace continuum_ompl
