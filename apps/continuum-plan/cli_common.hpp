/// @file cli_common.hpp
/// Shared pieces of the continuum-plan subcommands: exit codes, strict number parsing, output.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "continuum/common/types.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/model/arm_model.hpp"
#include "continuum/planning/timed_path.hpp"

namespace cli {

/// Documented exit codes of continuum-plan.
enum ExitCode : int {
  kExitOk = 0,            ///< success
  kExitInternal = 1,      ///< a bug or an unexpected system failure
  kExitBadInput = 2,      ///< bad arguments or input files (message on stderr)
  kExitNotConverged = 3,  ///< ik: no configuration within tolerance; trace: planning failed
  kExitDsf = 4,           ///< validate: no duration passes (dynamic simulation failure)
};

/// State shared by all subcommands: global options, and the action chosen by the parser.
struct Context {
  std::string arm_file;         ///< --arm FILE (JSON), empty for the default arm
  std::function<int()> action;  ///< set by the selected subcommand's callback
  /// The arm: default, or loaded from --arm (throws continuum::InputError).
  continuum::ArmModel arm() const;
};

/// Parses a finite decimal number; throws continuum::InputError naming @p what otherwise.
double parseNumber(const std::string& text, const std::string& what);

/// Parses --tube: a radius [m] (positive, finite), or std::nullopt for "off"; throws InputError
/// naming @p what otherwise.
std::optional<double> parseTubeRadius(const std::string& text, const std::string& what);

/// requireReplaceableFile, and the folder @p file would be written in exists and is writable:
/// an output that cannot be written is refused before any work (and before other outputs).
void requireWritableOutput(const std::string& file, const std::string& what);

/// The longest trajectory `validate` and `retime` simulate [s] (as the Python package's
/// validate): their searches simulate up to 8x it, so a longer one would run for hours.
inline constexpr double kMaxSimulatedDuration_s = 3600.0;

/// Throws InputError when the trajectory read from @p file lasts over kMaxSimulatedDuration_s.
void requireSimulatableDuration(const continuum::TimedPath& path, const std::string& file);

/// Throws InputError when @p file_a and @p file_b name the same file (one would overwrite the
/// other); @p what_a / @p what_b name the options.
void requireDistinctFiles(const std::string& file_a, const std::string& what_a,
                          const std::string& file_b, const std::string& what_b);

/// @p j as one line of JSON; bytes that are not UTF-8 (a file name may hold any) become U+FFFD.
std::string jsonLine(const nlohmann::json& j);

/// A CLI11 check refusing an empty value (an option given as "" would otherwise read as absent).
CLI::Validator nonEmptyValue();

/// Parses exactly six numbers as a configuration [m]; throws InputError naming @p what.
continuum::Configuration parseConfiguration(const std::vector<std::string>& texts,
                                            const std::string& what);

/// Throws InputError naming the first section and actuator whose length change is infeasible.
void requireFeasible(const continuum::ArmModel& arm, const continuum::Configuration& q,
                     const std::string& what);

/// A number with 9 significant digits ("%.9g").
using continuum::formatNumber;

/// "x y z" with 9 significant digits.
std::string formatVector(const Eigen::VectorXd& v);

/// Registration of each subcommand (one file each).
void registerFk(CLI::App& app, Context& context);
void registerIk(CLI::App& app, Context& context);
void registerDemo(CLI::App& app, Context& context);
void registerTrace(CLI::App& app, Context& context);
void registerValidate(CLI::App& app, Context& context);
void registerRetime(CLI::App& app, Context& context);
void registerScenarios(CLI::App& app, Context& context);
void registerReproduce(CLI::App& app, Context& context);
void registerView(CLI::App& app, Context& context);

}  // namespace cli
