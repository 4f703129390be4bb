// Internal: the container of the binary cache files (reachability map, BF look-up table) and the
// atomic streaming writer they share.
//
// Layout, every integer little-endian whatever the host, doubles as their IEEE-754 bits:
//   offset  0  char[8]  magic (which kind of file)
//           8  u32      format version
//          12  u32      byte-order mark 0x01020304 (written little-endian: bytes 04 03 02 01)
//          16  u64      P, bytes of the parameter block
//          24  u64      N, bytes of the payload
//          32  u64      checksum of bytes 0..31, the parameter block and the payload
//          40  P bytes  parameters (what the file was built for; the reader checks them)
//      40 + P  N bytes  payload (the arrays)
// The file is exactly 40 + P + N bytes long. A reader checks the size before it allocates
// anything, so a corrupt length cannot make it allocate more than the file holds.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace continuum {
namespace detail {

inline constexpr std::size_t kCacheHeaderBytes = 40;
inline constexpr std::uint32_t kByteOrderMark = 0x01020304u;

/// 64-bit checksum of a byte stream, fed in pieces (a word-wise multiply-xor hash; a change of
/// any one 8-byte word of the stream always changes the result).
class StreamChecksum {
 public:
  void update(const void* data, std::size_t size);
  std::uint64_t finish() const;

 private:
  void word(std::uint64_t w) { h_ = (h_ ^ w) * 0x100000001B3ull + 0x9E3779B97F4A7C15ull; }
  std::uint64_t h_ = 0xCBF29CE484222325ull;
  std::uint64_t length_ = 0;
  unsigned char pending_[8] = {};
  std::size_t pending_size_ = 0;
};

/// Little-endian encoder of a parameter block.
class ParamWriter {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int b = 0; b < 4; ++b) u8(static_cast<std::uint8_t>(v >> (8 * b)));
  }
  void u64(std::uint64_t v) {
    for (int b = 0; b < 8; ++b) u8(static_cast<std::uint8_t>(v >> (8 * b)));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

/// Little-endian decoder of a parameter block; every read past its end throws InputError
/// naming @p where.
class ParamReader {
 public:
  ParamReader(const std::string& bytes, std::string where)
      : bytes_(bytes), where_(std::move(where)) {}
  std::uint8_t u8();
  std::uint32_t u32();
  std::uint64_t u64();
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  double f64();
  /// Throws unless every byte was read.
  void expectEnd() const;

 private:
  const std::string& bytes_;
  std::string where_;
  std::size_t at_ = 0;
};

/// One array of the payload: @p count elements of @p element_size (1, 4 or 8) bytes each, in
/// host order in memory; written and read as little-endian.
struct PayloadPiece {
  const void* data;
  std::size_t element_size;
  std::size_t count;
  std::size_t bytes() const { return element_size * count; }
};
struct PayloadTarget {
  void* data;
  std::size_t element_size;
  std::size_t count;
  std::size_t bytes() const { return element_size * count; }
};

/// Writes a cache file atomically: a unique temporary file in the same folder (mkstemp), the
/// header, @p params and the payload, fsync, then rename over @p file. Two processes writing the
/// same file at once each rename a complete file; on any error (unwritable folder, full disk,
/// file-size limit) the temporary file is removed and InputError names @p what and @p file.
void writeCacheFile(const std::string& file, const std::string& what, const char (&magic)[8],
                    std::uint32_t version, const std::string& params,
                    const std::vector<PayloadPiece>& payload);

/// An open cache file whose header was checked (magic, version, byte order, size = 40 + P + N).
class CacheFileReader {
 public:
  /// Throws InputError "<what> '<file>': <reason>" for a missing file, a directory, a zero-length
  /// or short file, a wrong magic, another format version, a wrong byte-order mark, or a size
  /// that disagrees with the header.
  CacheFileReader(const std::string& file, const std::string& what, const char (&magic)[8],
                  std::uint32_t version);
  ~CacheFileReader();
  CacheFileReader(const CacheFileReader&) = delete;
  CacheFileReader& operator=(const CacheFileReader&) = delete;

  const std::string& params() const { return params_; }
  std::uint64_t payloadBytes() const { return payload_bytes_; }
  /// "<what> '<file>': " for messages.
  const std::string& where() const { return where_; }
  /// Reads the whole payload into @p targets (their byte sizes must add up to payloadBytes(),
  /// else InputError) and verifies the checksum (InputError "checksum mismatch").
  void readPayload(const std::vector<PayloadTarget>& targets);

 private:
  int fd_ = -1;
  std::string where_;
  std::string params_;
  std::uint64_t payload_bytes_ = 0;
  std::uint64_t stored_checksum_ = 0;
  StreamChecksum checksum_;
};

/// Throws InputError unless @p file is missing or a regular file: a write renames a new file
/// over it, which must not replace a directory, a device (/dev/null) or a pipe.
void checkReplaceableFile(const std::string& file, const std::string& what);

/// Throws InputError "'<file>' is a directory" / "cannot open '<file>': <reason>" unless
/// @p file names something that is not a directory and can be opened for reading.
void checkReadableFile(const std::string& file, const std::string& what);

}  // namespace detail
}  // namespace continuum
