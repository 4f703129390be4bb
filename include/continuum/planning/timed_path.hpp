/// @file timed_path.hpp
/// A planned trajectory: configurations with cumulative times and planned tips, and its CSV form
/// (the file `continuum-plan trace` writes and `continuum-plan validate` reads).
#pragma once

#include <string>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"

namespace continuum {

/// Configurations q[k] [m] to be reached at cumulative times time_s[k] [s] (time_s[0] = 0,
/// strictly increasing), and the planned tips tip_m[k] = FK(q[k]) [m]. All three vectors have
/// the same length.
struct TimedPath {
  std::vector<double> time_s;
  std::vector<Configuration> q;
  std::vector<Vector3> tip_m;

  std::size_t size() const { return q.size(); }
  double duration() const { return time_s.empty() ? 0.0 : time_s.back(); }
};

/// Builds a TimedPath from configurations and their times, filling the tips by FK.
TimedPath makeTimedPath(const ArmModel& arm, std::vector<Configuration> q,
                        std::vector<double> time_s);

/// The CSV header of a trajectory file.
inline const char* kTimedPathCsvHeader = "t,l12,l13,l22,l23,l32,l33,x,y,z";

/// Writes @p path as CSV (header kTimedPathCsvHeader: t [s], the 6 length changes [m], the
/// planned tip x y z [m]; 17 significant digits) to @p file,
/// atomically: a temporary file in the same folder renamed over the target, so a failure never
/// leaves a half-written file. Throws InputError if the file cannot be written.
void writeTimedPathCsv(const std::string& file, const TimedPath& path);

/// Reads a trajectory CSV. Throws InputError naming the line for: a missing or unreadable file,
/// a wrong header, a wrong number of fields, non-numeric or non-finite values, fewer than two
/// rows, a first time other than 0, non-increasing times, a configuration outside the feasible
/// set of @p arm, or tip columns that disagree with FK(q) by more than 1e-6 m (made for another
/// arm).
TimedPath readTimedPathCsv(const std::string& file, const ArmModel& arm);

}  // namespace continuum
