// The binary cache files (reachability map, BF look-up table) under faults: truncated,
// bit-flipped, zero-length, padded, wrong-version and wrong-parameter files are refused by
// load() with a clear error and rebuilt (with a warning) by loadOrBuild, which then holds exactly
// what a fresh build holds; concurrent writers leave a valid file; an unwritable folder or a full
// disk (file-size limit) leaves no partial file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "continuum/common/error.hpp"
#include "continuum/planning/lookup_table.hpp"
#include "continuum/workspace/reachability.hpp"

namespace continuum {
namespace {

namespace fs = std::filesystem;

const ArmModel kArm;

std::string tempDir(const std::string& name) {
  const std::string d = "/tmp/continuum_cache_" + std::to_string(::getpid()) + "_" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string readBytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Files in @p dir other than @p keep (temporary files left behind, for instance).
std::vector<std::string> otherFiles(const std::string& dir, const std::string& keep) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().string() != keep) out.push_back(e.path().string());
  }
  return out;
}

std::string loadError(const std::function<void()>& load) {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Byte offsets worth corrupting in a file of @p size bytes: every header byte, the parameter
// block, and a spread over the payload (first, last and about 200 between).
std::vector<std::size_t> corruptionOffsets(std::size_t size) {
  std::vector<std::size_t> at;
  for (std::size_t k = 0; k < std::min<std::size_t>(size, 200); ++k) at.push_back(k);
  for (std::size_t k = 200; k < size; k += std::max<std::size_t>(1, size / 200)) at.push_back(k);
  at.push_back(size - 1);
  return at;
}

// ---- the BF table ---------------------------------------------------------------------------

bool sameTable(const LookupTable& a, const LookupTable& b) {
  if (a.cubeCount() != b.cubeCount() || a.configurationCount() != b.configurationCount() ||
      a.samplesPerCoordinate() != b.samplesPerCoordinate() || a.cubeSize() != b.cubeSize()) {
    return false;
  }
  for (std::size_t c = 0; c < a.cubeCount(); ++c) {
    if (a.cube(c) != b.cube(c)) return false;
    const IndexSpan x = a.configurationsOfCube(c), y = b.configurationsOfCube(c);
    if (x.size != y.size || !std::equal(x.begin(), x.end(), y.begin())) return false;
  }
  return true;
}

class LutFaults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { fresh_ = new LookupTable(LookupTable::build(kArm, 5, 0.05, 1)); }
  static void TearDownTestSuite() {
    delete fresh_;
    fresh_ = nullptr;
  }
  // loadOrBuild on a damaged file: rebuilt (warning naming the problem), equal to a fresh
  // build, and the file replaced by a valid one.
  void expectRebuilt(const std::string& file, const std::string& problem) {
    bool built = false;
    std::string warning;
    const LookupTable t = loadOrBuildLookupTable(file, kArm, 5, 0.05, 1, &built, &warning);
    EXPECT_TRUE(built) << problem;
    EXPECT_NE(warning.find(problem), std::string::npos) << warning;
    EXPECT_NE(warning.find("rebuilt"), std::string::npos) << warning;
    EXPECT_TRUE(sameTable(t, *fresh_));
    EXPECT_TRUE(sameTable(LookupTable::load(file, kArm), *fresh_));
  }
  static LookupTable* fresh_;
};
LookupTable* LutFaults::fresh_ = nullptr;

TEST_F(LutFaults, ZeroLengthTruncatedAndPaddedFilesAreRefusedThenRebuilt) {
  const std::string dir = tempDir("lut_cut");
  const std::string good = dir + "/good.lut";
  fresh_->save(good);
  const std::string bytes = readBytes(good);
  const std::string file = dir + "/t.lut";
  writeBytes(file, "");
  EXPECT_NE(loadError([&] { LookupTable::load(file, kArm); }).find("zero-length"),
            std::string::npos);
  expectRebuilt(file, "zero-length");
  for (std::size_t keep : {std::size_t{3}, std::size_t{8}, std::size_t{39}, std::size_t{40},
                           std::size_t{60}, bytes.size() / 2, bytes.size() - 1}) {
    writeBytes(file, bytes.substr(0, keep));
    const std::string error = loadError([&] { LookupTable::load(file, kArm); });
    EXPECT_TRUE(error.find("truncated") != std::string::npos ||
                error.find("bad magic") != std::string::npos)
        << keep << ": " << error;
    writeBytes(file, bytes.substr(0, keep));
    expectRebuilt(file, error.substr(error.find("': ") + 3));
  }
  writeBytes(file, bytes + "x");
  EXPECT_NE(loadError([&] { LookupTable::load(file, kArm); }).find("padded"), std::string::npos);
  fs::remove_all(dir);
}

TEST_F(LutFaults, EveryBitFlipIsDetected) {
  const std::string dir = tempDir("lut_flip");
  const std::string file = dir + "/f.lut";
  fresh_->save(file);
  const std::string bytes = readBytes(file);
  int flips = 0;
  for (std::size_t at : corruptionOffsets(bytes.size())) {
    for (int bit : {0, 5, 7}) {
      std::string v = bytes;
      v[at] = static_cast<char>(v[at] ^ (1 << bit));
      writeBytes(file, v);
      const std::string error = loadError([&] { LookupTable::load(file, kArm); });
      EXPECT_FALSE(error.empty()) << "flip of bit " << bit << " at byte " << at << " loaded";
      ++flips;
    }
  }
  EXPECT_GT(flips, 600);
  // And loadOrBuild recovers from one.
  std::string v = bytes;
  v[bytes.size() / 2] ^= 1;
  writeBytes(file, v);
  expectRebuilt(file, "checksum mismatch");
  fs::remove_all(dir);
}

TEST_F(LutFaults, WrongVersionAndWrongParametersAreRebuilt) {
  const std::string dir = tempDir("lut_param");
  const std::string file = dir + "/p.lut";
  fresh_->save(file);
  std::string v = readBytes(file);
  v[8] = 1;  // format version 1, the unchecked layout of before
  writeBytes(file, v);
  EXPECT_NE(loadError([&] { LookupTable::load(file, kArm); }).find("format version 1, expected"),
            std::string::npos);
  expectRebuilt(file, "format version 1");
  // Another arm.
  ArmParameters other;
  other.section_length_m = 0.3;
  LookupTable::build(ArmModel(other), 5, 0.05, 1).save(file);
  EXPECT_NE(loadError([&] { LookupTable::load(file, kArm); }).find("other arm parameters"),
            std::string::npos);
  expectRebuilt(file, "other arm parameters");
  // Another cube size, another m.
  LookupTable::build(kArm, 5, 0.04, 1).save(file);
  expectRebuilt(file, "cube size");
  LookupTable::build(kArm, 4, 0.05, 1).save(file);
  expectRebuilt(file, "samples per coordinate");
  fs::remove_all(dir);
}

TEST_F(LutFaults, DirectoryIsAClearError) {
  const std::string dir = tempDir("lut_dir");
  EXPECT_NE(loadError([&] { LookupTable::load(dir, kArm); }).find("is a directory"),
            std::string::npos);
  EXPECT_NE(
      loadError([&] { loadOrBuildLookupTable(dir, kArm, 5, 0.05, 1); }).find("is a directory"),
      std::string::npos);
  fs::remove_all(dir);
}

TEST_F(LutFaults, ConcurrentWritersLeaveAValidFile) {
  const std::string dir = tempDir("lut_race");
  const std::string file = dir + "/race.lut";
  const LookupTable other = LookupTable::build(kArm, 4, 0.05, 1);
  for (int round = 0; round < 10; ++round) {
    std::vector<std::thread> writers;
    for (int w = 0; w < 4; ++w) {
      writers.emplace_back([&, w] { (w % 2 == 0 ? *fresh_ : other).save(file); });
    }
    for (auto& t : writers) t.join();
    const LookupTable loaded = LookupTable::load(file, kArm);
    EXPECT_TRUE(sameTable(loaded, *fresh_) || sameTable(loaded, other));
    EXPECT_TRUE(otherFiles(dir, file).empty());
  }
  fs::remove_all(dir);
}

TEST_F(LutFaults, UnwritableFolderLeavesNothing) {
  const std::string dir = tempDir("lut_nowrite");
  const std::string blocker = dir + "/plain-file";
  writeBytes(blocker, "x");
  // A folder that does not exist, a path through a regular file, and a read-only file system.
  for (const std::string& file :
       {dir + "/missing/t.lut", blocker + "/t.lut", std::string("/proc/continuum_t.lut")}) {
    const std::string error = loadError([&] { fresh_->save(file); });
    EXPECT_NE(error.find("cannot write look-up table"), std::string::npos) << error;
    EXPECT_FALSE(fs::exists(file));
  }
  EXPECT_EQ(otherFiles(dir, blocker).size(), 0u);
  fs::remove_all(dir);
}

// A full disk, simulated by a file-size limit (write fails with EFBIG instead of ENOSPC).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    old_handler_ = ::signal(SIGXFSZ, SIG_IGN);
    ::getrlimit(RLIMIT_FSIZE, &old_);
    rlimit small = old_;
    small.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &small);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    ::signal(SIGXFSZ, old_handler_);
  }

 private:
  rlimit old_{};
  sighandler_t old_handler_;
};

TEST_F(LutFaults, FullDiskLeavesNoPartialFileAndKeepsTheOldOne) {
  const std::string dir = tempDir("lut_full");
  const std::string file = dir + "/full.lut";
  const LookupTable small = LookupTable::build(kArm, 3, 0.05, 1);
  small.save(file);
  const std::string before = readBytes(file);
  ASSERT_GT(readBytes(file).size(), 0u);
  std::string error;
  {
    FileSizeLimit limit(4096);  // the m = 5 table is larger
    error = loadError([&] { fresh_->save(file); });
  }
  EXPECT_NE(error.find("cannot write look-up table"), std::string::npos) << error;
  EXPECT_EQ(readBytes(file), before);  // the previous complete file is untouched
  EXPECT_TRUE(otherFiles(dir, file).empty());
  fs::remove_all(dir);
}

// ---- the reachability map -------------------------------------------------------------------

ReachabilityOptions smallOptions() {
  ReachabilityOptions o;
  o.samples = 20'000;
  o.seed = 7;
  o.threads = 1;
  return o;
}

bool sameMap(const ReachabilityMap& a, const ReachabilityMap& b) {
  if (a.binnedTips() != b.binnedTips() || a.reachableCubeCount() != b.reachableCubeCount() ||
      a.bounds().size() != b.bounds().size()) {
    return false;
  }
  for (std::size_t n = 0; n < a.bounds().size(); ++n) {
    const CubeIndex c = a.bounds().fromLinear(n);
    if (a.sampleCount(c) != b.sampleCount(c) || a.reachable(c) != b.reachable(c)) return false;
  }
  return true;
}

class ReachFaults : public ::testing::Test {
 protected:
  ReachFaults() : grid_(0.05), fresh_(ReachabilityMap::build(kArm, grid_, smallOptions())) {}
  void expectRebuilt(const std::string& file, const std::string& problem) {
    std::string warning;
    const ReachabilityMap m =
        ReachabilityMap::loadOrBuild(file, kArm, grid_, smallOptions(), &warning);
    EXPECT_GT(m.buildSeconds(), 0.0) << problem;  // built, not loaded
    EXPECT_NE(warning.find(problem), std::string::npos) << warning;
    EXPECT_NE(warning.find("rebuilt"), std::string::npos) << warning;
    EXPECT_TRUE(sameMap(m, fresh_));
    EXPECT_TRUE(sameMap(ReachabilityMap::load(file, kArm, grid_), fresh_));
  }
  std::string loadErrorOf(const std::string& file) {
    return loadError([&] { ReachabilityMap::load(file, kArm, grid_); });
  }
  WorkspaceGrid grid_;
  ReachabilityMap fresh_;
};

TEST_F(ReachFaults, ZeroLengthTruncatedAndPaddedFilesAreRefusedThenRebuilt) {
  const std::string dir = tempDir("reach_cut");
  const std::string good = dir + "/good.bin";
  fresh_.save(good);
  const std::string bytes = readBytes(good);
  const std::string file = dir + "/t.bin";
  writeBytes(file, "");
  EXPECT_NE(loadErrorOf(file).find("zero-length"), std::string::npos);
  expectRebuilt(file, "zero-length");
  for (std::size_t keep : {std::size_t{5}, std::size_t{8}, std::size_t{39}, std::size_t{41},
                           bytes.size() / 2, bytes.size() - 1}) {
    writeBytes(file, bytes.substr(0, keep));
    const std::string error = loadErrorOf(file);
    EXPECT_TRUE(error.find("truncated") != std::string::npos ||
                error.find("not a reachability map") != std::string::npos)
        << keep << ": " << error;
    expectRebuilt(file, error.substr(error.find("': ") + 3));
  }
  writeBytes(file, bytes + "xy");
  EXPECT_NE(loadErrorOf(file).find("padded"), std::string::npos);
  fs::remove_all(dir);
}

TEST_F(ReachFaults, EveryBitFlipIsDetected) {
  const std::string dir = tempDir("reach_flip");
  const std::string file = dir + "/f.bin";
  fresh_.save(file);
  const std::string bytes = readBytes(file);
  for (std::size_t at : corruptionOffsets(bytes.size())) {
    for (int bit : {0, 6}) {
      std::string v = bytes;
      v[at] = static_cast<char>(v[at] ^ (1 << bit));
      writeBytes(file, v);
      EXPECT_FALSE(loadErrorOf(file).empty()) << "flip of bit " << bit << " at byte " << at;
    }
  }
  std::string v = bytes;
  v[bytes.size() - 3] ^= 4;
  writeBytes(file, v);
  expectRebuilt(file, "checksum mismatch");
  fs::remove_all(dir);
}

TEST_F(ReachFaults, WrongVersionAndWrongParametersAreRebuilt) {
  const std::string dir = tempDir("reach_param");
  const std::string file = dir + "/p.bin";
  fresh_.save(file);
  std::string v = readBytes(file);
  v[8] = 3;
  writeBytes(file, v);
  EXPECT_NE(loadErrorOf(file).find("format version 3, expected"), std::string::npos);
  expectRebuilt(file, "format version 3");
  // The layout of before this format (magic "CRMAP001", no header) is not a map of this kind.
  writeBytes(file, "CRMAP001" + std::string(200, '\0'));
  expectRebuilt(file, "bad magic");
  ArmParameters other;
  other.section_length_m = 0.3;
  ReachabilityMap::build(ArmModel(other), grid_, smallOptions()).save(file);
  EXPECT_NE(loadErrorOf(file).find("another arm"), std::string::npos);
  expectRebuilt(file, "another arm");
  ReachabilityMap::build(kArm, WorkspaceGrid(0.04), smallOptions()).save(file);
  expectRebuilt(file, "another grid");
  ReachabilityOptions more = smallOptions();
  more.samples = 30'000;
  ReachabilityMap::build(kArm, grid_, more).save(file);
  expectRebuilt(file, "other sampling options");
  fs::remove_all(dir);
}

TEST_F(ReachFaults, DirectoryConcurrencyUnwritableAndFullDisk) {
  const std::string dir = tempDir("reach_misc");
  EXPECT_NE(loadErrorOf(dir).find("is a directory"), std::string::npos);
  EXPECT_NE(loadError([&] {
              ReachabilityMap::loadOrBuild(dir, kArm, grid_, smallOptions());
            }).find("is a directory"),
            std::string::npos);
  // Concurrent writers of two different maps: the file is always one of them, whole.
  const std::string file = dir + "/race.bin";
  ReachabilityOptions more = smallOptions();
  more.samples = 30'000;
  const ReachabilityMap other = ReachabilityMap::build(kArm, grid_, more);
  for (int round = 0; round < 10; ++round) {
    std::vector<std::thread> writers;
    for (int w = 0; w < 4; ++w)
      writers.emplace_back([&, w] { (w % 2 ? other : fresh_).save(file); });
    for (auto& t : writers) t.join();
    const ReachabilityMap loaded = ReachabilityMap::load(file, kArm, grid_);
    EXPECT_TRUE(sameMap(loaded, fresh_) || sameMap(loaded, other));
    EXPECT_TRUE(otherFiles(dir, file).empty());
  }
  // Unwritable places.
  for (const std::string& f :
       {dir + "/missing/m.bin", file + "/m.bin", std::string("/proc/continuum_m.bin")}) {
    EXPECT_NE(loadError([&] { fresh_.save(f); }).find("cannot write reachability map"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(f));
  }
  // A full disk keeps the old file and leaves no temporary one.
  const std::string before = readBytes(file);
  std::string error;
  {
    FileSizeLimit limit(1024);
    error = loadError([&] { fresh_.save(file); });
  }
  EXPECT_NE(error.find("cannot write reachability map"), std::string::npos) << error;
  EXPECT_EQ(readBytes(file), before);
  EXPECT_TRUE(otherFiles(dir, file).empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace continuum
