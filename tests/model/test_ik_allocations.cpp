// The IK allocates nothing on the heap: this program replaces the global operator new with one
// that counts, and counts what solveIk and solveIkInBox allocate while they run.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <vector>

#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "continuum/planning/goal_configuration.hpp"

namespace {
long g_allocations = 0;  // the tests run on one thread
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace continuum {
namespace {

const ArmModel kArm;

TEST(IkAllocations, TheCounterSeesAnAllocation) {
  const long before = g_allocations;
  std::vector<double> v(16, 1.0);
  EXPECT_GE(g_allocations - before, 1);
  EXPECT_EQ(v.size(), 16u);
}

TEST(IkAllocations, SolvesFromRandomStartsAllocateNothing) {
  Rng rng(31);
  const double l_max = kArm.lengthLimit();
  long allocations = 0;
  int restarts = 0, converged = 0;
  for (int k = 0; k < 1000; ++k) {
    const Configuration start = sampleFeasible(l_max, rng);
    const Configuration goal = sampleFeasible(l_max, rng);
    // Every fifth target beyond reach, so that restarts and the iteration cap are exercised.
    const Vector3 target = tipPosition(kArm, goal) * (k % 5 == 4 ? 1.3 : 1.0);
    const long before = g_allocations;
    const IkResult free = solveIk(kArm, start, target);
    const IkResult boxed = solveIkInBox(kArm, start, target, goal, 0.2 * l_max);
    allocations += g_allocations - before;
    restarts += free.restarts;
    converged += (free.converged() ? 1 : 0) + (boxed.converged() ? 1 : 0);
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(restarts, 0);
  EXPECT_GT(converged, 1000);
}

}  // namespace
}  // namespace continuum
