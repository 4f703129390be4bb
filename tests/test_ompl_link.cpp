// Proves the OMPL and FCL build and link path of the adapter library.
#include <gtest/gtest.h>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <memory>

#include "continuum_ompl/build_info.hpp"

TEST(OmplLink, ReportsVersionsAndBuildsABoxSpace) {
  EXPECT_NE(continuum_ompl::dependencyVersions().find("OMPL 1.5"), std::string::npos);
  EXPECT_EQ(continuum_ompl::boxSpaceDimension(0.02), 6u);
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
