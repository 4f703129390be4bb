#include "continuum/io/file_io.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "continuum/common/error.hpp"
#include "io/cache_file.hpp"

namespace continuum {

void requireReplaceableFile(const std::string& file) { detail::checkReplaceableFile(file, ""); }

std::string formatNumber(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string formatFixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

void writeFileAtomically(const std::string& file, const std::string& content) {
  detail::checkReplaceableFile(file, "");
  std::string temp = file + ".tmp.XXXXXX";
  std::vector<char> name(temp.begin(), temp.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    throw InputError("cannot write '" + file + "': " + std::strerror(errno));
  }
  temp = name.data();
  ::fchmod(fd, 0644);  // mkstemp creates 0600; results are meant to be shared like any file
  const char* data = content.data();
  std::size_t left = content.size();
  int error = 0;
  while (left > 0 && error == 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno != EINTR) error = errno;
      continue;
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  // A full disk may only show at fsync (delayed allocation).
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && std::rename(temp.c_str(), file.c_str()) != 0) error = errno;
  if (error != 0) {
    std::remove(temp.c_str());
    throw InputError("cannot write '" + file + "': " + std::strerror(error));
  }
}

namespace {

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

// @p s fit for a one-line message: control and non-ASCII bytes as \xNN, at most 60 bytes.
std::string printable(const std::string& s) {
  std::string out;
  for (std::size_t k = 0; k < s.size() && k < 60; ++k) {
    const auto c = static_cast<unsigned char>(s[k]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  if (s.size() > 60) out += "...";
  return out;
}

}  // namespace

std::vector<std::vector<double>> readNumericCsv(const std::string& file,
                                                const std::string& expected_header,
                                                std::vector<int>* line_numbers) {
  if (line_numbers != nullptr) line_numbers->clear();
  detail::checkReadableFile(file, "");
  std::ifstream in(file);
  if (!in) throw InputError("cannot open '" + file + "': " + std::strerror(errno));
  std::string line;
  if (!std::getline(in, line))
    throw InputError("'" + file + "' is empty (expected header '" + expected_header + "')");
  if (trim(line) != expected_header) {
    throw InputError("'" + file + "' line 1: header must be '" + expected_header + "' (got '" +
                     printable(trim(line)) + "')");
  }
  std::size_t columns = 1;
  for (char c : expected_header) columns += (c == ',');
  std::vector<std::vector<double>> rows;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty()) continue;
    std::vector<double> row;
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) {
      const std::string text = trim(field);
      char* end = nullptr;
      errno = 0;
      const double value = std::strtod(text.c_str(), &end);
      // The whole field must be the number (an embedded NUL must not end it early).
      if (text.empty() || end != text.c_str() + text.size()) {
        throw InputError("'" + file + "' line " + std::to_string(line_number) + ": '" +
                         printable(text) + "' is not a number");
      }
      // Overflow gives +-inf; underflow (ERANGE with a tiny value) is read as that tiny value.
      if (!std::isfinite(value)) {
        throw InputError("'" + file + "' line " + std::to_string(line_number) + ": '" +
                         printable(text) + "' is not finite");
      }
      row.push_back(value);
    }
    if (!trim(line).empty() && trim(line).back() == ',') {  // a trailing empty field
      throw InputError("'" + file + "' line " + std::to_string(line_number) +
                       ": empty field after the last comma");
    }
    if (row.size() != columns) {
      throw InputError("'" + file + "' line " + std::to_string(line_number) + ": expected " +
                       std::to_string(columns) + " fields, got " + std::to_string(row.size()));
    }
    rows.push_back(std::move(row));
    if (line_numbers != nullptr) line_numbers->push_back(line_number);
  }
  return rows;
}

}  // namespace continuum
