/// @file target_files.hpp
/// Files of the planning inputs: a waypoint polyline as CSV with header `x,y,z` and sphere
/// obstacles as CSV with header `x,y,z,radius` (metres, one row each). Writers are atomic (a
/// temporary file renamed over the target) and use 17 significant digits, so a round trip is
/// exact. Readers throw InputError naming the file and line for: a missing or unreadable file,
/// a wrong header, a wrong number of fields, a non-numeric or non-finite value (NaN, inf), a
/// non-positive radius, an empty file, and a waypoints file without data rows (an obstacles
/// file with the header alone means "no obstacles"). Thread-safe (no shared state).
#pragma once

#include <string>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/geometry/sphere.hpp"

namespace continuum {

/// The header of a waypoints file.
inline const char* kWaypointsCsvHeader = "x,y,z";
/// The header of an obstacles file.
inline const char* kObstaclesCsvHeader = "x,y,z,radius";

/// Reads waypoints [m] (at least one row).
std::vector<Vector3> readWaypointsCsv(const std::string& file);
/// Writes waypoints [m]; throws InputError for a non-finite value or an unwritable file.
void writeWaypointsCsv(const std::string& file, const std::vector<Vector3>& waypoints_m);

/// Reads sphere obstacles [m] (radius > 0); the header alone gives none.
std::vector<Sphere> readObstaclesCsv(const std::string& file);
/// Writes sphere obstacles [m] (possibly none: the header alone); throws InputError for a bad
/// sphere (validateSpheres) or an unwritable file.
void writeObstaclesCsv(const std::string& file, const std::vector<Sphere>& obstacles);

/// The CSV text that writeWaypointsCsv / writeObstaclesCsv write.
std::string waypointsCsvText(const std::vector<Vector3>& waypoints_m);
std::string obstaclesCsvText(const std::vector<Sphere>& obstacles);

}  // namespace continuum
