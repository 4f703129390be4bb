#include "cli_common.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <unistd.h>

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

std::optional<double> parseTubeRadius(const std::string& text, const std::string& what) {
  if (text == "off") return std::nullopt;
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0' || !std::isfinite(value) || !(value > 0.0)) {
    throw InputError(what + " must be a positive radius in metres or 'off' (got '" + text + "')");
  }
  return value;
}

void requireSimulatableDuration(const continuum::TimedPath& path, const std::string& file) {
  if (!path.time_s.empty() && path.time_s.back() > kMaxSimulatedDuration_s) {
    throw continuum::InputError(file + ": the trajectory lasts " + std::to_string(path.time_s.back()) +
                                " s; validate and retime simulate trajectories of at most 3600 s");
  }
}

void requireWritableOutput(const std::string& file, const std::string& what) {
  continuum::requireReplaceableFile(file);
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(file).parent_path();
  const std::string folder = parent.empty() ? std::string(".") : parent.string();
  std::error_code error;
  if (!fs::is_directory(folder, error)) {
    throw InputError("cannot write " + what + " '" + file + "': the folder '" + folder +
                     "' does not exist");
  }
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw InputError("cannot write " + what + " '" + file + "': the folder '" + folder +
                     "' is not writable");
  }
}

void requireDistinctFiles(const std::string& file_a, const std::string& what_a,
                          const std::string& file_b, const std::string& what_b) {
  namespace fs = std::filesystem;
  std::error_code error;
  // weakly_canonical resolves "./", ".." and symbolic links of the parts that exist.
  const fs::path a = fs::weakly_canonical(fs::absolute(file_a, error), error);
  const fs::path b = fs::weakly_canonical(fs::absolute(file_b, error), error);
  if (!error && a == b) {
    throw InputError(what_a + " and " + what_b + " name the same file '" + file_b +
                     "' (one would overwrite the other)");
  }
}

std::string jsonLine(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

CLI::Validator nonEmptyValue() {
  return CLI::Validator(
      [](std::string& value) { return value.empty() ? std::string("must not be empty") : ""; },
      "", "NONEMPTY");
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
