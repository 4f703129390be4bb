#include "io/cache_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>

#include "continuum/common/error.hpp"

namespace continuum {
namespace detail {

namespace {

constexpr bool kHostLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
constexpr std::size_t kBlockBytes = std::size_t{1} << 22;

std::uint64_t loadLe64(const unsigned char* p) {
  std::uint64_t v = 0;
  for (int b = 7; b >= 0; --b) v = (v << 8) | p[b];
  return v;
}

std::uint32_t loadLe32(const unsigned char* p) {
  std::uint32_t v = 0;
  for (int b = 3; b >= 0; --b) v = (v << 8) | p[b];
  return v;
}

void storeLe64(unsigned char* p, std::uint64_t v) {
  for (int b = 0; b < 8; ++b) p[b] = static_cast<unsigned char>(v >> (8 * b));
}

void storeLe32(unsigned char* p, std::uint32_t v) {
  for (int b = 0; b < 4; ++b) p[b] = static_cast<unsigned char>(v >> (8 * b));
}

// Reverses the bytes of every element (host order <-> little-endian on a big-endian host).
void swapElements(unsigned char* p, std::size_t element_size, std::size_t count) {
  if (element_size <= 1) return;
  for (std::size_t e = 0; e < count; ++e)
    std::reverse(p + e * element_size, p + (e + 1) * element_size);
}

std::string errnoText() { return std::strerror(errno); }

bool writeAll(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, std::min(size, kBlockBytes));
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// Reads exactly @p size bytes; false on error or early end of file.
bool readAll(int fd, void* data, std::size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, std::min(size, kBlockBytes));
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

void StreamChecksum::update(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  length_ += size;
  while (pending_size_ > 0 && pending_size_ < 8 && size > 0) {
    pending_[pending_size_++] = *p++;
    --size;
  }
  if (pending_size_ == 8) {
    word(loadLe64(pending_));
    pending_size_ = 0;
  }
  for (; size >= 8; size -= 8, p += 8) word(loadLe64(p));
  for (; size > 0; --size) pending_[pending_size_++] = *p++;
}

std::uint64_t StreamChecksum::finish() const {
  StreamChecksum copy = *this;
  std::uint64_t tail = 0;
  for (std::size_t b = 0; b < copy.pending_size_; ++b)
    tail |= std::uint64_t{copy.pending_[b]} << (8 * b);
  copy.word(tail);
  copy.word(copy.length_);
  std::uint64_t h = copy.h_;
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  return h;
}

std::uint8_t ParamReader::u8() {
  if (at_ >= bytes_.size()) throw InputError(where_ + "parameter block too short");
  return static_cast<std::uint8_t>(bytes_[at_++]);
}

std::uint32_t ParamReader::u32() {
  std::uint32_t v = 0;
  for (int b = 0; b < 4; ++b) v |= std::uint32_t{u8()} << (8 * b);
  return v;
}

std::uint64_t ParamReader::u64() {
  std::uint64_t v = 0;
  for (int b = 0; b < 8; ++b) v |= std::uint64_t{u8()} << (8 * b);
  return v;
}

double ParamReader::f64() {
  const std::uint64_t bits = u64();
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void ParamReader::expectEnd() const {
  if (at_ != bytes_.size()) throw InputError(where_ + "parameter block has extra bytes");
}

void checkReadableFile(const std::string& file, const std::string& what) {
  struct stat st {};
  const std::string prefix = what.empty() ? "" : what + " ";
  if (::stat(file.c_str(), &st) != 0) {
    throw InputError("cannot open " + prefix + "'" + file + "': " + errnoText());
  }
  if (S_ISDIR(st.st_mode)) throw InputError(prefix + "'" + file + "' is a directory, not a file");
}

void checkReplaceableFile(const std::string& file, const std::string& what) {
  struct stat st {};
  const std::string prefix = what.empty() ? "" : what + " ";
  if (::lstat(file.c_str(), &st) != 0) return;  // missing (or unreachable: the write will say)
  if (S_ISDIR(st.st_mode))
    throw InputError("cannot write " + prefix + "'" + file + "': it is a directory");
  if (S_ISLNK(st.st_mode)) {
    if (::stat(file.c_str(), &st) != 0) return;  // a dangling link is replaced like a missing file
  }
  if (!S_ISREG(st.st_mode)) {
    throw InputError("cannot write " + prefix + "'" + file +
                     "': it exists and is not a regular file (a device or pipe is not replaced)");
  }
}

namespace {

// A unique temporary file beside @p file (mkstemp), mode 0644; its name into @p temp.
int openTemporary(const std::string& file, const std::string& fail, std::string& temp) {
  temp = file + ".tmp.XXXXXX";
  std::vector<char> name(temp.begin(), temp.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw InputError(fail + errnoText());
  temp = name.data();
  ::fchmod(fd, 0644);
  return fd;
}

// Writes the payload little-endian in blocks, feeding @p checksum; errno-style error or 0.
int writePayload(int fd, const std::vector<PayloadPiece>& payload, StreamChecksum& checksum) {
  std::vector<unsigned char> swapped;
  for (const PayloadPiece& piece : payload) {
    const auto* p = static_cast<const unsigned char*>(piece.data);
    std::size_t left = piece.bytes();
    while (left > 0) {
      const std::size_t n = std::min(left, kBlockBytes);
      const unsigned char* block = p;
      if (!kHostLittleEndian && piece.element_size > 1) {
        swapped.assign(p, p + n);
        swapElements(swapped.data(), piece.element_size, n / piece.element_size);
        block = swapped.data();
      }
      checksum.update(block, n);
      if (!writeAll(fd, block, n)) return errno != 0 ? errno : EIO;
      p += n;
      left -= n;
    }
  }
  return 0;
}

}  // namespace

void writeCacheFile(const std::string& file, const std::string& what, const char (&magic)[8],
                    std::uint32_t version, const std::string& params,
                    const std::vector<PayloadPiece>& payload) {
  checkReplaceableFile(file, what);
  const std::string fail = "cannot write " + what + " '" + file + "': ";
  std::string temp;
  const int fd = openTemporary(file, fail, temp);
  std::uint64_t payload_bytes = 0;
  for (const PayloadPiece& piece : payload) payload_bytes += piece.bytes();
  unsigned char header[kCacheHeaderBytes] = {};
  std::memcpy(header, magic, 8);
  storeLe32(header + 8, version);
  storeLe32(header + 12, kByteOrderMark);
  storeLe64(header + 16, params.size());
  storeLe64(header + 24, payload_bytes);
  StreamChecksum checksum;
  checksum.update(header, 32);
  checksum.update(params.data(), params.size());
  int error = 0;
  if (!writeAll(fd, header, sizeof header) || !writeAll(fd, params.data(), params.size())) {
    error = errno != 0 ? errno : EIO;
  }
  if (error == 0) error = writePayload(fd, payload, checksum);
  if (error == 0) {
    unsigned char sum[8];
    storeLe64(sum, checksum.finish());
    if (::pwrite(fd, sum, sizeof sum, 32) != static_cast<ssize_t>(sizeof sum)) {
      error = errno != 0 ? errno : EIO;
    }
  }
  // A full disk may only show at fsync (delayed allocation).
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && std::rename(temp.c_str(), file.c_str()) != 0) error = errno;
  if (error != 0) {
    std::remove(temp.c_str());
    throw InputError(fail + std::strerror(error));
  }
}

CacheFileReader::CacheFileReader(const std::string& file, const std::string& what,
                                 const char (&magic)[8], std::uint32_t version)
    : where_(what + " '" + file + "': ") {
  checkReadableFile(file, what);
  fd_ = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw InputError("cannot open " + what + " '" + file + "': " + errnoText());
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(where_ + "not a regular file");
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  auto fail = [&](const std::string& reason) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(where_ + reason);
  };
  if (size == 0) fail("zero-length file");
  unsigned char header[kCacheHeaderBytes] = {};
  const std::size_t head = static_cast<std::size_t>(std::min<std::uint64_t>(size, sizeof header));
  if (!readAll(fd_, header, head)) fail("cannot read: " + errnoText());
  if (head < 8 || std::memcmp(header, magic, 8) != 0) fail("not a " + what + " file (bad magic)");
  if (head < kCacheHeaderBytes) fail("truncated header (" + std::to_string(size) + " bytes)");
  const std::uint32_t file_version = loadLe32(header + 8);
  if (file_version != version) {
    fail("format version " + std::to_string(file_version) + ", expected " +
         std::to_string(version));
  }
  if (loadLe32(header + 12) != kByteOrderMark) fail("wrong byte-order mark");
  const std::uint64_t param_bytes = loadLe64(header + 16);
  payload_bytes_ = loadLe64(header + 24);
  stored_checksum_ = loadLe64(header + 32);
  const std::uint64_t body = size - kCacheHeaderBytes;
  if (param_bytes > body || payload_bytes_ != body - param_bytes) {
    fail("truncated or padded file (" + std::to_string(size) + " bytes, the header announces " +
         std::to_string(kCacheHeaderBytes) + " + " + std::to_string(param_bytes) + " + " +
         std::to_string(payload_bytes_) + ")");
  }
  if (param_bytes > 4096)
    fail("implausible parameter block (" + std::to_string(param_bytes) + " bytes)");
  params_.resize(param_bytes);
  if (!readAll(fd_, params_.data(), params_.size())) fail("truncated parameter block");
  checksum_.update(header, 32);
  checksum_.update(params_.data(), params_.size());
}

CacheFileReader::~CacheFileReader() {
  if (fd_ >= 0) ::close(fd_);
}

void CacheFileReader::readPayload(const std::vector<PayloadTarget>& targets) {
  std::uint64_t total = 0;
  for (const PayloadTarget& t : targets) total += t.bytes();
  if (total != payload_bytes_) {
    throw InputError(where_ + "payload of " + std::to_string(payload_bytes_) +
                     " bytes disagrees with its parameters (" + std::to_string(total) + " bytes)");
  }
  for (const PayloadTarget& t : targets) {
    auto* p = static_cast<unsigned char*>(t.data);
    std::size_t left = t.bytes();
    while (left > 0) {
      const std::size_t n = std::min(left, kBlockBytes);
      if (!readAll(fd_, p, n)) throw InputError(where_ + "truncated payload");
      checksum_.update(p, n);
      if (!kHostLittleEndian) swapElements(p, t.element_size, n / t.element_size);
      p += n;
      left -= n;
    }
  }
  if (checksum_.finish() != stored_checksum_) {
    throw InputError(where_ + "checksum mismatch (corrupt file)");
  }
}

}  // namespace detail
}  // namespace continuum
