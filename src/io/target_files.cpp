#include "continuum/io/target_files.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "continuum/common/error.hpp"
#include "continuum/io/file_io.hpp"

namespace continuum {

namespace {

std::string format17(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.17g", value);
  return buffer;
}

}  // namespace

std::string waypointsCsvText(const std::vector<Vector3>& waypoints_m) {
  std::string out = std::string(kWaypointsCsvHeader) + "\n";
  for (std::size_t n = 0; n < waypoints_m.size(); ++n) {
    const Vector3& p = waypoints_m[n];
    if (!p.allFinite()) throw InputError("waypoint " + std::to_string(n + 1) + " is not finite");
    out += format17(p.x()) + "," + format17(p.y()) + "," + format17(p.z()) + "\n";
  }
  return out;
}

std::string obstaclesCsvText(const std::vector<Sphere>& obstacles) {
  validateSpheres(obstacles);
  std::string out = std::string(kObstaclesCsvHeader) + "\n";
  for (const Sphere& s : obstacles) {
    out += format17(s.centre_m.x()) + "," + format17(s.centre_m.y()) + "," +
           format17(s.centre_m.z()) + "," + format17(s.radius_m) + "\n";
  }
  return out;
}

void writeWaypointsCsv(const std::string& file, const std::vector<Vector3>& waypoints_m) {
  writeFileAtomically(file, waypointsCsvText(waypoints_m));
}

void writeObstaclesCsv(const std::string& file, const std::vector<Sphere>& obstacles) {
  writeFileAtomically(file, obstaclesCsvText(obstacles));
}

std::vector<Vector3> readWaypointsCsv(const std::string& file) {
  std::vector<int> lines;
  const auto rows = readNumericCsv(file, kWaypointsCsvHeader, &lines);
  if (rows.empty()) throw InputError("'" + file + "' has no waypoint (only the header)");
  std::vector<Vector3> out;
  out.reserve(rows.size());
  for (const auto& row : rows) out.emplace_back(row[0], row[1], row[2]);
  return out;
}

std::vector<Sphere> readObstaclesCsv(const std::string& file) {
  std::vector<int> lines;
  const auto rows = readNumericCsv(file, kObstaclesCsvHeader, &lines);
  std::vector<Sphere> out;
  for (std::size_t n = 0; n < rows.size(); ++n) {
    if (rows[n][3] <= 0.0) {
      throw InputError("'" + file + "' line " + std::to_string(lines[n]) +
                       ": radius must be positive (got " + format17(rows[n][3]) + ")");
    }
    out.push_back({Vector3(rows[n][0], rows[n][1], rows[n][2]), rows[n][3]});
  }
  return out;
}

}  // namespace continuum
