#include "retime_report.hpp"

#include <cmath>
#include <sstream>

#include "continuum/io/file_io.hpp"

namespace cli {

namespace {

nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json retimeJson(const continuum::RetimeResult& r, const continuum::RetimeOptions& o) {
  nlohmann::json j;
  j["verdict"] = r.passed ? "pass" : "DSF";
  j["rms_limit_m"] = o.validation.rms_limit_m;
  j["rms_margin"] = o.rms_margin;
  const continuum::ValidationResult& in = r.input_validation;
  j["input"] = {{"verdict", in.passed ? "pass" : "DSF"},
                {"duration_s", in.passed ? nlohmann::json(in.duration_s) : nlohmann::json(nullptr)},
                {"rms_m", finiteOrNull(in.rms_m)},
                {"planned_duration_s", in.planned_duration_s},
                {"simulations", in.simulations}};
  if (r.passed) {
    j["retimed"] = {{"duration_s", r.duration_s},          {"rms_m", r.check.rms_m},
                    {"max_error_m", r.check.max_error_m},  {"rows", r.path.size()},
                    {"added_rows", r.added_rows},          {"uniform_kept", r.uniform_kept},
                    {"rounds_improved", r.rounds_improved}};
    j["retimed_over_input"] =
        in.passed ? nlohmann::json(r.duration_s / in.duration_s) : nlohmann::json(nullptr);
    j["retimed_over_estimate"] = r.duration_s / r.estimate_s;
  } else {
    j["retimed"] = nullptr;
  }
  j["estimate_s"] = r.estimate_s;
  j["simulations"] = r.simulations;
  return j;
}

std::string retimeText(const nlohmann::json& j) {
  auto number = [](const nlohmann::json& v) {
    return v.is_null() ? std::string("-") : continuum::formatNumber(v.get<double>());
  };
  std::ostringstream out;
  out << "verdict " << j["verdict"].get<std::string>() << '\n'
      << "input_verdict " << j["input"]["verdict"].get<std::string>() << '\n'
      << "input_duration_s " << number(j["input"]["duration_s"]) << '\n';
  if (!j["retimed"].is_null()) {
    out << "retimed_duration_s " << number(j["retimed"]["duration_s"]) << '\n'
        << "retimed_rms_m " << number(j["retimed"]["rms_m"]) << '\n'
        << "retimed_over_input " << number(j["retimed_over_input"]) << '\n';
  }
  out << "estimate_s " << number(j["estimate_s"]) << '\n'
      << "simulations " << j["simulations"].get<int>() << '\n';
  return out.str();
}

}  // namespace cli
