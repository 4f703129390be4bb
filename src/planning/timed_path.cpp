#include "continuum/planning/timed_path.hpp"

#include <cstdio>

#include "continuum/common/error.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/kinematics.hpp"

namespace continuum {

TimedPath makeTimedPath(const ArmModel& arm, std::vector<Configuration> q,
                        std::vector<double> time_s) {
  if (q.size() != time_s.size()) {
    throw InputError("makeTimedPath: configurations and times differ in length");
  }
  TimedPath path;
  path.q = std::move(q);
  path.time_s = std::move(time_s);
  path.tip_m.reserve(path.q.size());
  for (const auto& c : path.q) path.tip_m.push_back(tipPosition(arm, c));
  return path;
}

void writeTimedPathCsv(const std::string& file, const TimedPath& path) {
  std::string out = std::string(kTimedPathCsvHeader) + "\n";
  char buffer[32];
  auto append = [&](double v, bool last) {
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    out += buffer;
    out += last ? '\n' : ',';
  };
  for (std::size_t k = 0; k < path.size(); ++k) {
    append(path.time_s[k], false);
    for (int m = 0; m < kConfigurationSize; ++m) append(path.q[k][m], false);
    for (int m = 0; m < 3; ++m) append(path.tip_m[k][m], m == 2);
  }
  writeFileAtomically(file, out);
}

TimedPath readTimedPathCsv(const std::string& file, const ArmModel& arm) {
  const auto rows = readNumericCsv(file, kTimedPathCsvHeader);
  if (rows.size() < 2) {
    throw InputError("'" + file + "' must hold at least 2 trajectory rows (got " +
                     std::to_string(rows.size()) + ")");
  }
  TimedPath path;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& row = rows[k];
    const std::string where = "'" + file + "' row " + std::to_string(k + 1);
    if (k == 0 && row[0] != 0.0) throw InputError(where + ": the first time must be 0");
    if (k > 0 && !(row[0] > path.time_s.back())) {
      throw InputError(where + ": times must be strictly increasing");
    }
    Configuration q;
    for (int m = 0; m < kConfigurationSize; ++m) q[m] = row[1 + m];
    if (!isFeasible(q, arm.lengthLimit(), 1e-9)) {
      throw InputError(where + ": configuration is outside the feasible set (|l| <= " +
                       std::to_string(arm.lengthLimit()) + " m per actuator)");
    }
    const Vector3 tip(row[7], row[8], row[9]);
    const Vector3 fk = tipPosition(arm, q);
    if ((fk - tip).norm() > 1e-6) {
      throw InputError(where + ": tip columns disagree with the configuration's FK by " +
                       std::to_string((fk - tip).norm()) + " m (made for another arm?)");
    }
    path.time_s.push_back(row[0]);
    path.q.push_back(q);
    path.tip_m.push_back(fk);
  }
  return path;
}

}  // namespace continuum
