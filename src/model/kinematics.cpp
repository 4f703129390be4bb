#include "continuum/model/kinematics.hpp"

#include <cmath>
#include <stdexcept>

#include "continuum/common/error.hpp"
#include "model/arm_shape.hpp"

namespace continuum {
namespace {

void checkSection(int section) {
  if (section < 0 || section >= kSectionCount) {
    throw InputError("section index must be 0, 1 or 2");
  }
}

}  // namespace

SectionCurve sectionCurve(const ArmModel& arm, const Configuration& q, int section) {
  checkSection(section);
  const double r = arm.actuatorOffset();
  const double l2 = q[2 * section], l3 = q[2 * section + 1];
  const double u = (l2 + l3) / r;
  const double v = (l3 - l2) / (std::sqrt(3.0) * r);
  return {std::hypot(u, v), std::atan2(v, u)};
}

Vector3 tipPosition(const ArmModel& arm, const Configuration& q) {
  return detail::shapePoint(detail::armShape(arm, q));
}

std::array<Pose, kSectionCount + 1> sectionFrames(const ArmModel& arm, const Configuration& q) {
  const detail::ArmShape shape = detail::armShape(arm, q);
  std::array<Pose, kSectionCount + 1> frames;
  for (int i = 0; i < kSectionCount; ++i) {
    const detail::SectionShape& s = shape.section[i];
    frames[i + 1].position =
        frames[i].position + frames[i].rotation * detail::sectionOffset(s, shape.length_m);
    frames[i + 1].rotation = frames[i].rotation * detail::rotationMatrix(s);
  }
  return frames;
}

Vector3 backbonePoint(const ArmModel& arm, const Configuration& q, int section, double xi) {
  checkSection(section);
  return detail::shapePoint(detail::armShape(arm, q, section, xi));
}

std::vector<Vector3> backbonePoints(const ArmModel& arm, const Configuration& q,
                                    int samples_per_section) {
  if (samples_per_section < 1) throw InputError("samples_per_section must be >= 1");
  std::vector<Vector3> points;
  points.reserve(kSectionCount * samples_per_section + 1);
  points.push_back(Vector3::Zero());
  const double L = arm.sectionLength();
  Pose base;
  for (int i = 0; i < kSectionCount; ++i) {
    detail::SectionShape local{};
    for (int k = 1; k <= samples_per_section; ++k) {
      const double xi = static_cast<double>(k) / samples_per_section;
      local = detail::sectionShape(arm, q[2 * i], q[2 * i + 1], xi);
      points.push_back(base.position + base.rotation * detail::sectionOffset(local, L));
    }
    // local now holds xi = 1: advance the base frame to this section's tip.
    base.position += base.rotation * detail::sectionOffset(local, L);
    base.rotation = base.rotation * detail::rotationMatrix(local);
  }
  return points;
}

PointJacobian tipJacobian(const ArmModel& arm, const Configuration& q, Vector3* tip) {
  return detail::shapeJacobian(detail::armShape(arm, q), tip);
}

PointJacobian backboneJacobian(const ArmModel& arm, const Configuration& q, int section, double xi,
                               Vector3* point) {
  checkSection(section);
  return detail::shapeJacobian(detail::armShape(arm, q, section, xi), point);
}

}  // namespace continuum
