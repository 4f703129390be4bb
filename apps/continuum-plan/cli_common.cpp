#include "cli_common.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "continuum/common/error.hpp"
#include "continuum/model/feasible_set.hpp"

namespace cli {

using continuum::InputError;

continuum::ArmModel Context::arm() const {
  if (arm_file.empty()) return continuum::ArmModel();
  return continuum::ArmModel(continuum::loadArmParameters(arm_file));
}

double parseNumber(const std::string& text, const std::string& what) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0') {
    throw InputError(what + " must be a number (got '" + text + "')");
  }
  // Overflow gives +-inf (refused); an underflow (ERANGE, |value| tiny) is that tiny value.
  if (!std::isfinite(value)) {
    throw InputError(what + " must be finite (got '" + text + "')");
  }
  return value;
}

continuum::Configuration parseConfiguration(const std::vector<std::string>& texts,
                                            const std::string& what) {
  if (texts.size() != continuum::kConfigurationSize) {
    throw InputError(what + " needs 6 numbers L12 L13 L22 L23 L32 L33 (got " +
                     std::to_string(texts.size()) + ")");
  }
  static const char* names[] = {"L12", "L13", "L22", "L23", "L32", "L33"};
  continuum::Configuration q;
  for (int k = 0; k < continuum::kConfigurationSize; ++k) {
    q[k] = parseNumber(texts[k], what + " " + names[k]);
  }
  return q;
}

void requireFeasible(const continuum::ArmModel& arm, const continuum::Configuration& q,
                     const std::string& what) {
  const double l_max = arm.lengthLimit();
  for (int i = 0; i < continuum::kSectionCount; ++i) {
    const double l2 = q[2 * i], l3 = q[2 * i + 1];
    const double lengths[3] = {continuum::redundantLength(l2, l3), l2, l3};
    for (int j = 0; j < 3; ++j) {
      if (std::abs(lengths[j]) > l_max + 1e-12) {
        throw InputError(what + " is outside the feasible set: section " + std::to_string(i + 1) +
                         " actuator " + std::to_string(j + 1) + " length change " +
                         formatNumber(lengths[j]) + " m exceeds l_max = " + formatNumber(l_max) +
                         " m");
      }
    }
  }
}

std::string formatVector(const Eigen::VectorXd& v) {
  std::string out;
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    if (k > 0) out += ' ';
    out += formatNumber(v[k]);
  }
  return out;
}

}  // namespace cli
