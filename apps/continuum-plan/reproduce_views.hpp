/// @file reproduce_views.hpp
/// The viewer pages of `reproduce`: one page per scenario with its planners' trajectories
/// (<out>/view/<scenario>.html, docs/viewer.md).
#pragma once

#include <string>
#include <vector>

#include "continuum/experiments/reproduce.hpp"
#include "continuum/model/arm_model.hpp"

namespace cli {

/// Writes <out_dir>/view/<scenario id>.html for every scenario with at least one planned
/// trajectory (the first seed's runs of BF, IK-Global and IK-Seq, overlaid, with their
/// simulated tip paths). Returns the files written.
std::vector<std::string> writeReproduceViews(const continuum::ArmModel& arm,
                                             const continuum::ReproduceResult& result,
                                             const std::string& out_dir);

}  // namespace cli
