// Proves the OMPL and FCL build and link path of the adapter library.
#include <gtest/gtest.h>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <ompl/config.h>
#include <memory>

#include "continuum_ompl/length_state_space.hpp"

// The adapter is built against Debian's OMPL 1.5 and its state space works through OMPL.
TEST(OmplLink, BuiltAgainstOmpl15AndTheStateSpaceWorks) {
  EXPECT_EQ(OMPL_MAJOR_VERSION, 1);
  EXPECT_EQ(OMPL_MINOR_VERSION, 5);
  auto space = std::make_shared<continuum_ompl::LengthStateSpace>(continuum::ArmModel());
  space->setup();
  EXPECT_EQ(space->getDimension(), 6u);
}

TEST(OmplLink, FclDetectsSphereContact) {
  auto a = std::make_shared<fcl::Sphered>(0.1);
  auto b = std::make_shared<fcl::Sphered>(0.1);
  fcl::CollisionObjectd oa(a), ob(b);
  ob.setTranslation(fcl::Vector3d(0.15, 0, 0));
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(&oa, &ob, request, result);
  EXPECT_TRUE(result.isCollision());
  ob.setTranslation(fcl::Vector3d(0.25, 0, 0));
  result.clear();
  fcl::collide(&oa, &ob, request, result);
  EXPECT_FALSE(result.isCollision());
}
