// Shared by the libFuzzer harnesses (scripts/fuzz.sh): the readers under test take a file name,
// so every input is written to an in-memory file (memfd) and read back through /proc/self/fd.
// A reader may throw continuum::InputError (bad input, the documented answer); anything else -
// another exception, a crash, a sanitizer report, a leak, a hang - is a finding.
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "continuum/common/error.hpp"

namespace continuum_fuzz {

/// The path of an in-memory file that holds exactly @p data.
inline const std::string& fileWith(const std::uint8_t* data, std::size_t size) {
  static const int fd = [] {
    const int f = ::memfd_create("continuum-fuzz", 0);
    if (f < 0) {
      std::perror("memfd_create");
      std::abort();
    }
    return f;
  }();
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  if (::ftruncate(fd, 0) != 0 || ::lseek(fd, 0, SEEK_SET) != 0) std::abort();
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n <= 0) std::abort();
    done += static_cast<std::size_t>(n);
  }
  return path;
}

/// Runs @p read on the file; InputError is the accepted way to refuse an input.
template <class Read>
int readAccepting(const std::uint8_t* data, std::size_t size, const Read& read) {
  const std::string& file = fileWith(data, size);
  try {
    read(file);
  } catch (const continuum::InputError&) {
  }
  return 0;
}

}  // namespace continuum_fuzz

#include <vector>

#include "../../src/cache_file.hpp"

namespace continuum_fuzz {

/// For the cache-file harnesses: half of the inputs (even sizes) get a correct checksum written
/// into the header, so that the fuzzer also reaches the parsing behind the checksum; the other
/// half keep theirs and exercise its check.
inline std::vector<std::uint8_t> withChecksumFixed(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> v(data, data + size);
  if (size % 2 != 0 || size < continuum::detail::kCacheHeaderBytes) return v;
  continuum::detail::StreamChecksum sum;
  sum.update(v.data(), 32);
  sum.update(v.data() + 40, size - 40);
  const std::uint64_t h = sum.finish();
  for (int b = 0; b < 8; ++b)
    v[32 + static_cast<std::size_t>(b)] = static_cast<std::uint8_t>(h >> (8 * b));
  return v;
}

}  // namespace continuum_fuzz
