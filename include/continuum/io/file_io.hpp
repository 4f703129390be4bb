/// @file file_io.hpp
/// Small file helpers shared by every writer and reader of the library.
#pragma once

#include <string>
#include <vector>

namespace continuum {

/// @p value with 9 significant digits ("%.9g"): every number the library writes to a file.
std::string formatNumber(double value);
/// @p value with @p digits digits after the point ("%.*f"), for reports.
std::string formatFixed(double value, int digits);

/// Writes @p content to @p file atomically (temporary file in the same folder, then rename).
/// Throws InputError naming the file if it cannot be written.
void writeFileAtomically(const std::string& file, const std::string& content);

/// Throws InputError unless @p file is missing or a regular file, i.e. unless a write may
/// rename a new file over it (never over a directory, a device such as /dev/null, or a pipe).
/// Lets a command refuse an output location before doing any work.
void requireReplaceableFile(const std::string& file);

/// Reads a CSV file with the given header. Returns the rows as numbers (every field parsed as
/// a finite double). Blank lines are skipped. Throws InputError naming the file and line for a
/// missing file, a wrong header, a wrong field count, or a non-numeric / non-finite field.
/// @p line_numbers, if not null, receives the 1-based file line of each row (for messages).
std::vector<std::vector<double>> readNumericCsv(const std::string& file,
                                                const std::string& expected_header,
                                                std::vector<int>* line_numbers = nullptr);

}  // namespace continuum
