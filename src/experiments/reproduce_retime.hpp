// The reproduce experiment's retiming phase (private): after the validations, every planned
// trajectory retimed (docs/retime.md) and the first seed's retimed trajectory tried on the
// mismatched plant.
#pragma once

#include "continuum/experiments/reproduce.hpp"

namespace continuum::detail {

/// Retimes every used, planned cell of @p r over the worker pool (cells whose path equals an
/// earlier seed's take its result), writes the retimed trajectories into out_dir, and with a
/// plant mismatch validates the first seeds' retimed trajectories against that plant.
void retimeAll(const ArmModel& arm, ReproduceResult& r, const ReproduceProgressFn& progress);

}  // namespace continuum::detail
