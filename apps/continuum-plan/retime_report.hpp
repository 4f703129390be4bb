/// @file retime_report.hpp
/// The report of a retiming, shared by `retime` and `trace --retime`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "continuum/execution/retime.hpp"

namespace cli {

/// {"verdict":"pass"|"DSF", "rms_limit_m", "rms_margin", "input":{"verdict","duration_s",
/// "rms_m","planned_duration_s","simulations"}, "retimed":{"duration_s","rms_m","max_error_m",
/// "rows","added_rows","uniform_kept","rounds_improved"} (null if DSF), "retimed_over_input",
/// "estimate_s", "retimed_over_estimate", "simulations"}.
nlohmann::json retimeJson(const continuum::RetimeResult& r, const continuum::RetimeOptions& o);

/// The same as "key value" lines.
std::string retimeText(const nlohmann::json& j);

}  // namespace cli
