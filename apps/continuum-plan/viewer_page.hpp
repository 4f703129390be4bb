/// @file viewer_page.hpp
/// The self-contained 3-D viewer page of `continuum-plan view` (also written by `trace --view`
/// and `reproduce`): one HTML file with three.js (Debian's libjs-three), the page's script and
/// the scene's data inlined, so that it opens from disk with no network (docs/viewer.md).
/// The page draws the arm by its exact kinematics from the embedded arm parameters.
#pragma once

#include <string>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/timed_path.hpp"
#include "continuum/planning/trace.hpp"
#include "continuum/workspace/collision.hpp"

namespace cli {

/// The header of the simulation CSV that `validate --sim-out` writes.
inline const char* kSimulationCsvHeader =
    "t_s,l12,l13,l22,l23,l32,l33,x,y,z,x_ref,y_ref,z_ref,p12_bar,p13_bar,p22_bar,p23_bar,"
    "p32_bar,p33_bar";

/// A simulated run (of `validate --sim-out`): simulated lengths and the planned (reference)
/// tip at increasing times from 0, on the simulation's own clock (the validated duration).
struct SimulatedRun {
  std::string name;
  std::vector<double> time_s;
  std::vector<continuum::Configuration> q_m;  ///< simulated lengths [m]
  std::vector<continuum::Vector3> ref_tip_m;  ///< planned tip at the same time [m]
};

/// Reads a `validate --sim-out` CSV. Throws InputError naming the file and line for a missing
/// or malformed file (kSimulationCsvHeader, numeric fields, at least two rows, times from 0
/// and increasing) or a simulated tip that is not FK(q) of @p arm within 1e-6 m (another arm).
SimulatedRun readSimulationCsv(const std::string& file, const continuum::ArmModel& arm);

/// One trajectory of the page, with its simulation if any.
struct ViewerTrajectory {
  std::string name;    ///< legend entry, e.g. "IK-Seq" or the file name
  std::string colour;  ///< CSS colour of its tip path, "#rrggbb"
  std::string note;    ///< one line under its name (e.g. its validation); may be empty
  continuum::TimedPath path;
  std::vector<SimulatedRun> simulations;  ///< zero or one in practice
  /// A simulated tip path without times (drawn as a static dashed line); may be empty [m].
  std::vector<continuum::Vector3> simulated_tip_path_m;
};

/// Everything a page shows.
struct ViewerScene {
  std::string title;
  std::vector<ViewerTrajectory> trajectories;  ///< at least one
  std::vector<continuum::Sphere> obstacles;    ///< [m]
  double safety_margin_m = 0.01;               ///< drawn as a toggleable shell [m]
  std::vector<continuum::Vector3> target_m;    ///< target polyline [m]; may be empty
  std::vector<std::string> notes;              ///< lines shown under the title
  /// Backbone samples per section of the body's capsules for the clearance readout (the
  /// planner's PlanSettings::validity.body_samples_per_section).
  int collision_samples_per_section = continuum::CollisionOptions{}.samples_per_section;
};

/// The scene of one planned trace: its path named @p name, the spheres @p obstacles, the target
/// polyline @p target_m, and the options' safety margin and body samples.
ViewerScene traceScene(const std::string& title, const std::string& name,
                       const continuum::TimedPath& path,
                       const std::vector<continuum::Vector3>& target_m,
                       const std::vector<continuum::Sphere>& obstacles,
                       const continuum::TraceOptions& options);

/// The colour of trajectory @p index named @p name: the plots' colour of a planner named BF,
/// IK-Global or IK-Seq (as `reproduce` names them), else the index's in a fixed palette.
std::string viewerColour(std::size_t index, const std::string& name = "");

/// The page's HTML for @p scene drawn with @p arm. Throws InputError for a scene without
/// trajectories.
std::string viewerPageHtml(const continuum::ArmModel& arm, const ViewerScene& scene);

/// Writes viewerPageHtml atomically to @p file (never a half-written page).
void writeViewerPage(const std::string& file, const continuum::ArmModel& arm,
                     const ViewerScene& scene);

}  // namespace cli
