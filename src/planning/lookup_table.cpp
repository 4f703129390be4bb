#include "continuum/planning/lookup_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>

#include <sys/stat.h>

#include "common/parallel.hpp"
#include "continuum/common/error.hpp"
#include "continuum/model/kinematics.hpp"
#include "io/cache_file.hpp"

namespace continuum {

namespace {

constexpr char kMagic[8] = {'C', 'N', 'T', 'L', 'U', 'T', '\0', '\0'};
// Version 1 was the unchecked layout of before; 2 is cache_file.hpp's (checksummed).
constexpr std::uint32_t kVersion = 2;

void fnv(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001B3ull;
  }
}

}  // namespace

std::uint64_t armKinematicsHash(const ArmModel& arm) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  const double values[3] = {arm.sectionLength(), arm.actuatorOffset(), arm.lengthLimit()};
  fnv(h, values, sizeof values);
  return h;
}

void LookupTable::initGrid(const ArmModel& arm, int samples, double cube_size_m) {
  if (samples < 2 || samples > kMaxSamplesPerCoordinate) {
    throw InputError("look-up table samples per coordinate must be in [2, " +
                     std::to_string(kMaxSamplesPerCoordinate) + "], got " +
                     std::to_string(samples));
  }
  if (!std::isfinite(cube_size_m) || !(cube_size_m > 0.0)) {
    throw InputError("look-up table cube size must be positive and finite [m], got " +
                     std::to_string(cube_size_m));
  }
  samples_ = samples;
  cube_size_m_ = cube_size_m;
  length_limit_m_ = arm.lengthLimit();
  arm_hash_ = armKinematicsHash(arm);
  section_states_.clear();
  state_of_.assign(static_cast<std::size_t>(samples) * samples, -1);
  for (int a = 0; a < samples; ++a) {
    for (int b = 0; b < samples; ++b) {
      const int twice = 2 * (a + b);
      if (twice >= samples - 1 && twice <= 3 * (samples - 1)) {
        state_of_[static_cast<std::size_t>(a) * samples + b] =
            static_cast<std::int32_t>(section_states_.size());
        section_states_.push_back({a, b});
      }
    }
  }
  const std::uint64_t S = section_states_.size();
  configuration_count_ = S * S * S;
  // Every tip lies within 3 L of the origin.
  const double reach = arm.totalLength();
  std::uint64_t cells = 1;
  for (int d = 0; d < 3; ++d) {
    const double lo = std::floor(-reach / cube_size_m) - 1.0;
    const double hi = std::floor(reach / cube_size_m) + 1.0;
    if (hi - lo + 1.0 > 2.0e9) throw InputError("look-up table cube size is too small to index");
    box_lo_[d] = static_cast<int>(lo);
    box_dims_[d] = static_cast<int>(hi - lo + 1.0);
    cells *= static_cast<std::uint64_t>(box_dims_[d]);
  }
  if (cells >= std::numeric_limits<std::uint32_t>::max()) {
    throw InputError("look-up table cube size " + std::to_string(cube_size_m) +
                     " m is too small: the arm's bounding box would have " + std::to_string(cells) +
                     " cubes (at most 2^32)");
  }
}

std::size_t LookupTable::sectionStatesFor(int samples) {
  if (samples < 2 || samples > kMaxSamplesPerCoordinate) {
    throw InputError("look-up table samples per coordinate must be in [2, " +
                     std::to_string(kMaxSamplesPerCoordinate) + "], got " +
                     std::to_string(samples));
  }
  std::size_t count = 0;
  for (int a = 0; a < samples; ++a) {
    for (int b = 0; b < samples; ++b) {
      const int twice = 2 * (a + b);
      count += (twice >= samples - 1 && twice <= 3 * (samples - 1)) ? 1 : 0;
    }
  }
  return count;
}

double LookupTable::gridStep() const { return 2.0 * length_limit_m_ / (samples_ - 1); }

std::size_t LookupTable::memoryBytes() const {
  return indices_.size() * sizeof(std::uint32_t) + offsets_.size() * sizeof(std::uint64_t) +
         cube_keys_.size() * sizeof(std::uint32_t) + state_of_.size() * sizeof(std::int32_t) +
         section_states_.size() * sizeof(section_states_[0]);
}

namespace {

// The cube key of every configuration of the grid, from one local transform per section state
// (every section is the same): tip = P0 + R0 (P1 + R1 P2).
class TipKeys {
 public:
  TipKeys(const ArmModel& arm, const std::vector<std::array<int, 2>>& section_states,
          double length_limit_m, int samples, double cube_size_m, std::array<int, 3> lo,
          std::array<int, 3> dims)
      : S_(section_states.size()), R_(S_), P_(S_), inv_(1.0 / cube_size_m), lo_(lo), dims_(dims) {
    for (std::size_t s = 0; s < S_; ++s) {
      Configuration q = Configuration::Zero();
      q[0] = length_limit_m * (2.0 * section_states[s][0] / (samples - 1) - 1.0);
      q[1] = length_limit_m * (2.0 * section_states[s][1] / (samples - 1) - 1.0);
      const auto frames = sectionFrames(arm, q);
      R_[s] = frames[1].rotation;
      P_[s] = frames[1].position;
    }
  }

  /// The first two sections' transform of row s01 = s0 S + s1.
  struct Row {
    Vector3 p;
    Matrix3 r;
  };
  Row row(std::size_t s01) const {
    const std::size_t s0 = s01 / S_, s1 = s01 % S_;
    return {P_[s0] + R_[s0] * P_[s1], R_[s0] * R_[s1]};
  }

  // The cube key of configuration (row, s2): the same arithmetic wherever it is called, so that
  // every pass bins a configuration into the same cube.
  std::uint32_t key(const Row& row, std::size_t s2) const {
    const Vector3 tip = row.p + row.r * P_[s2];
    const auto i = static_cast<std::uint32_t>(static_cast<int>(std::floor(tip.x() * inv_)) - lo_[0]);
    const auto j = static_cast<std::uint32_t>(static_cast<int>(std::floor(tip.y() * inv_)) - lo_[1]);
    const auto k = static_cast<std::uint32_t>(static_cast<int>(std::floor(tip.z() * inv_)) - lo_[2]);
    return (i * static_cast<std::uint32_t>(dims_[1]) + j) * static_cast<std::uint32_t>(dims_[2]) + k;
  }

  // Calls fn(index, key) for the configurations of the rows s01 in [begin, end), in index order.
  template <typename F>
  void forRows(std::size_t begin, std::size_t end, F&& fn) const {
    for (std::size_t s01 = begin; s01 < end; ++s01) {
      const Row r = row(s01);
      for (std::size_t s2 = 0; s2 < S_; ++s2) fn(s01 * S_ + s2, key(r, s2));
    }
  }

  // The key of configuration @p index; @p cached (the row of the last call) saves the row's
  // transform when consecutive calls share a row.
  std::uint32_t keyOf(std::uint32_t index, std::size_t& cached_row, Row& cached) const {
    const std::size_t s01 = index / S_;
    if (s01 != cached_row) {
      cached = row(s01);
      cached_row = s01;
    }
    return key(cached, index % S_);
  }

 private:
  std::size_t S_;
  std::vector<Matrix3> R_;
  std::vector<Vector3> P_;
  double inv_;
  std::array<int, 3> lo_, dims_;
};

// A non-empty cube of a bucket: its key and its number of configurations.
struct CubeCount {
  std::uint32_t key;
  std::uint32_t count;
};

// Sorts each bucket's slice of @p indices (ascending indices, partitioned by bucket) by cube
// key, keeping the index order within a cube (a counting sort in the slice, which fits in the
// cache); @p cubes[q] receives bucket q's non-empty cubes in key order.
void sortBuckets(const TipKeys& keys, const std::vector<std::uint64_t>& bucket_begin, int shift,
                 int threads, std::uint32_t* indices, std::vector<std::vector<CubeCount>>& cubes) {
  const std::size_t buckets = bucket_begin.size() - 1;
  const std::size_t span = std::size_t{1} << shift;
  const int workers = detail::resolveThreads(threads);
  struct Scratch {
    std::vector<std::uint32_t> copy, local, next;
  };
  std::vector<Scratch> scratch(static_cast<std::size_t>(workers));
  cubes.assign(buckets, {});
  detail::parallelForWorker(buckets, workers, [&](std::size_t q, int w) {
    const std::size_t begin = bucket_begin[q], end = bucket_begin[q + 1];
    if (begin == end) return;
    Scratch& sc = scratch[static_cast<std::size_t>(w)];
    sc.copy.assign(indices + begin, indices + end);
    sc.local.resize(sc.copy.size());
    sc.next.assign(span, 0);
    const std::size_t first_key = q << shift;
    std::size_t cached_row = std::numeric_limits<std::size_t>::max();
    TipKeys::Row row{Vector3::Zero(), Matrix3::Zero()};
    for (std::size_t i = 0; i < sc.copy.size(); ++i) {
      sc.local[i] = static_cast<std::uint32_t>(keys.keyOf(sc.copy[i], cached_row, row) - first_key);
      ++sc.next[sc.local[i]];
    }
    std::uint32_t slot = static_cast<std::uint32_t>(begin);
    for (std::size_t k = 0; k < span; ++k) {  // counts -> first slots
      const std::uint32_t n = sc.next[k];
      if (n == 0) continue;
      cubes[q].push_back({static_cast<std::uint32_t>(first_key + k), n});
      sc.next[k] = slot;
      slot += n;
    }
    for (std::size_t i = 0; i < sc.copy.size(); ++i) indices[sc.next[sc.local[i]]++] = sc.copy[i];
  });
}

}  // namespace

namespace {

// The bucket of a cube key: 2^shift consecutive keys, about 4096 buckets over the box.
int bucketShift(std::size_t cells) {
  int shift = 0;
  while ((cells >> shift) > 4096) ++shift;
  return shift;
}

}  // namespace

LookupTable LookupTable::build(const ArmModel& arm, int samples, double cube_size_m, int threads) {
  LookupTable t;
  t.initGrid(arm, samples, cube_size_m);
  const std::size_t S = t.section_states_.size();
  const TipKeys keys(arm, t.section_states_, t.length_limit_m_, samples, cube_size_m, t.box_lo_,
                     t.box_dims_);
  // A two-level counting sort by cube key, the keys recomputed in each pass instead of stored:
  // (1) the configurations per bucket (a range of 2^shift keys) in B contiguous blocks of
  // indices, so that the pass runs in parallel; (2) the indices partitioned by bucket (a few
  // thousand sequential write streams); (3) each bucket's slice sorted by key in the cache.
  // Every write stays local; the layout (cubes by key, indices ascending within a cube) depends
  // neither on B nor on the buckets.
  const auto& dims = t.box_dims_;
  const std::size_t cells = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  const std::size_t rows = S * S;
  const std::size_t B =
      std::min(static_cast<std::size_t>(detail::resolveThreads(threads)), rows);
  const int shift = bucketShift(cells);
  const std::size_t buckets = ((cells - 1) >> shift) + 1;
  std::vector<std::vector<std::uint64_t>> in_bucket(B);  // block b's configurations per bucket
  detail::parallelFor(B, threads, [&](std::size_t b) {
    in_bucket[b].assign(buckets, 0);
    keys.forRows(rows * b / B, rows * (b + 1) / B,
                 [&](std::size_t, std::uint32_t key) { ++in_bucket[b][key >> shift]; });
  });
  // Slot of block b's first configuration of each bucket: the buckets in key order, within a
  // bucket the blocks in index order.
  std::vector<std::uint64_t> bucket_begin(buckets + 1, 0);
  std::vector<std::vector<std::uint32_t>> next(B, std::vector<std::uint32_t>(buckets));
  for (std::size_t q = 0; q < buckets; ++q) {
    std::uint64_t slot = bucket_begin[q];
    for (std::size_t b = 0; b < B; ++b) {
      next[b][q] = static_cast<std::uint32_t>(slot);
      slot += in_bucket[b][q];
    }
    bucket_begin[q + 1] = slot;
  }
  t.indices_.resize(static_cast<std::size_t>(t.configuration_count_));
  detail::parallelFor(B, threads, [&](std::size_t b) {
    auto& cursor = next[b];
    keys.forRows(rows * b / B, rows * (b + 1) / B, [&](std::size_t index, std::uint32_t key) {
      t.indices_[cursor[key >> shift]++] = static_cast<std::uint32_t>(index);
    });
  });
  std::vector<std::vector<CubeCount>> cubes;
  sortBuckets(keys, bucket_begin, shift, threads, t.indices_.data(), cubes);
  t.offsets_.push_back(0);
  for (const auto& in : cubes) {
    for (const CubeCount& c : in) {
      t.cube_keys_.push_back(c.key);
      t.offsets_.push_back(t.offsets_.back() + c.count);
    }
  }
  return t;
}

Configuration LookupTable::configuration(std::uint32_t index) const {
  const auto g = gridCoordinates(index);
  Configuration q;
  for (int j = 0; j < kConfigurationSize; ++j) {
    q[j] = length_limit_m_ * (2.0 * g[static_cast<std::size_t>(j)] / (samples_ - 1) - 1.0);
  }
  return q;
}

std::array<int, kConfigurationSize> LookupTable::gridCoordinates(std::uint32_t index) const {
  const std::uint64_t S = section_states_.size();
  const std::uint64_t s2 = index % S, s1 = (index / S) % S, s0 = index / (S * S);
  const auto& a = section_states_[s0];
  const auto& b = section_states_[s1];
  const auto& c = section_states_[s2];
  return {a[0], a[1], b[0], b[1], c[0], c[1]};
}

std::int64_t LookupTable::indexOf(const std::array<int, kConfigurationSize>& g) const {
  std::int64_t index = 0;
  const auto S = static_cast<std::int64_t>(section_states_.size());
  for (int s = 0; s < kSectionCount; ++s) {
    const int a = g[static_cast<std::size_t>(2 * s)], b = g[static_cast<std::size_t>(2 * s + 1)];
    if (a < 0 || b < 0 || a >= samples_ || b >= samples_) return -1;
    const std::int32_t state = state_of_[static_cast<std::size_t>(a) * samples_ + b];
    if (state < 0) return -1;
    index = index * S + state;
  }
  return index;
}

std::int64_t LookupTable::findCube(const CubeIndex& cube) const {
  const int c[3] = {cube.i, cube.j, cube.k};
  std::uint64_t key = 0;
  for (int d = 0; d < 3; ++d) {
    const int r = c[d] - box_lo_[static_cast<std::size_t>(d)];
    if (r < 0 || r >= box_dims_[static_cast<std::size_t>(d)]) return -1;
    key = key * static_cast<std::uint64_t>(box_dims_[static_cast<std::size_t>(d)]) +
          static_cast<std::uint64_t>(r);
  }
  const auto it =
      std::lower_bound(cube_keys_.begin(), cube_keys_.end(), static_cast<std::uint32_t>(key));
  if (it == cube_keys_.end() || *it != key) return -1;
  return it - cube_keys_.begin();
}

bool LookupTable::holdsConfigurations(const CubeIndex& cube) const { return findCube(cube) >= 0; }

bool LookupTable::holdsConfigurationsAt(const Vector3& point_m) const {
  return point_m.allFinite() && holdsConfigurations(grid().cubeOf(point_m));
}

IndexSpan LookupTable::configurationsIn(const CubeIndex& cube) const {
  const std::int64_t c = findCube(cube);
  if (c < 0) return {};
  return configurationsOfCube(static_cast<std::size_t>(c));
}

CubeIndex LookupTable::cube(std::size_t c) const {
  std::uint32_t key = cube_keys_.at(c);
  int out[3] = {0, 0, 0};
  for (int d = 2; d >= 0; --d) {
    const auto dim = static_cast<std::uint32_t>(box_dims_[static_cast<std::size_t>(d)]);
    out[d] = static_cast<int>(key % dim) + box_lo_[static_cast<std::size_t>(d)];
    key /= dim;
  }
  return {out[0], out[1], out[2]};
}

IndexSpan LookupTable::configurationsOfCube(std::size_t c) const {
  return {indices_.data() + offsets_.at(c),
          static_cast<std::size_t>(offsets_.at(c + 1) - offsets_[c])};
}

void LookupTable::save(const std::string& file) const {
  detail::ParamWriter params;
  params.u64(arm_hash_);
  params.i32(samples_);
  params.f64(cube_size_m_);
  params.f64(length_limit_m_);
  for (int d = 0; d < 3; ++d) params.i32(box_lo_[static_cast<std::size_t>(d)]);
  for (int d = 0; d < 3; ++d) params.i32(box_dims_[static_cast<std::size_t>(d)]);
  params.u64(configuration_count_);
  params.u64(cube_keys_.size());
  detail::writeCacheFile(file, "look-up table", kMagic, kVersion, params.bytes(),
                         {{cube_keys_.data(), sizeof(std::uint32_t), cube_keys_.size()},
                          {offsets_.data(), sizeof(std::uint64_t), offsets_.size()},
                          {indices_.data(), sizeof(std::uint32_t), indices_.size()}});
}

LookupTable LookupTable::load(const std::string& file, const ArmModel& arm) {
  detail::CacheFileReader in(file, "look-up table", kMagic, kVersion);
  const std::string& where = in.where();
  detail::ParamReader params(in.params(), where);
  const std::uint64_t hash = params.u64();
  const std::int32_t samples = params.i32();
  const double size = params.f64();
  const double limit = params.f64();
  std::int32_t lo[3], dims[3];
  for (int d = 0; d < 3; ++d) lo[d] = params.i32();
  for (int d = 0; d < 3; ++d) dims[d] = params.i32();
  const std::uint64_t count = params.u64();
  const std::uint64_t cubes = params.u64();
  params.expectEnd();
  if (hash != armKinematicsHash(arm)) {
    throw InputError(where + "built for other arm parameters (L, r, l_max hash mismatch)");
  }
  LookupTable t;
  try {
    t.initGrid(arm, samples, size);
  } catch (const InputError& e) {
    throw InputError(where + e.what());
  }
  for (int d = 0; d < 3; ++d) {
    if (lo[d] != t.box_lo_[static_cast<std::size_t>(d)] ||
        dims[d] != t.box_dims_[static_cast<std::size_t>(d)]) {
      throw InputError(where + "inconsistent cube grid in the header");
    }
  }
  if (count != t.configuration_count_ || limit != t.length_limit_m_) {
    throw InputError(where + "inconsistent configuration count in the header");
  }
  const std::uint64_t cells = static_cast<std::uint64_t>(dims[0]) * dims[1] * dims[2];
  if (cubes > cells || cubes > count)
    throw InputError(where + "inconsistent cube count in the header");
  // The file's size was checked against the header: these arrays fit in what the file holds.
  if (cubes * 4 + (cubes + 1) * 8 + count * 4 != in.payloadBytes()) {
    throw InputError(where + "payload size disagrees with the header");
  }
  t.cube_keys_.resize(cubes);
  t.offsets_.resize(cubes + 1);
  t.indices_.resize(count);
  in.readPayload({{t.cube_keys_.data(), sizeof(std::uint32_t), t.cube_keys_.size()},
                  {t.offsets_.data(), sizeof(std::uint64_t), t.offsets_.size()},
                  {t.indices_.data(), sizeof(std::uint32_t), t.indices_.size()}});
  if (t.offsets_.front() != 0 || t.offsets_.back() != count)
    throw InputError(where + "corrupt cube offsets");
  for (std::size_t c = 0; c < cubes; ++c) {
    if (t.offsets_[c + 1] <= t.offsets_[c]) throw InputError(where + "corrupt cube offsets");
    if (t.cube_keys_[c] >= cells || (c > 0 && t.cube_keys_[c] <= t.cube_keys_[c - 1])) {
      throw InputError(where + "corrupt cube keys");
    }
  }
  for (std::uint32_t i : t.indices_) {
    if (i >= count) throw InputError(where + "corrupt configuration index");
  }
  return t;
}

}  // namespace continuum

namespace continuum {

LookupTable loadOrBuildLookupTable(const std::string& file, const ArmModel& arm, int samples,
                                   double cube_size_m, int threads, bool* built,
                                   std::string* warning, bool accept_any_samples) {
  if (built) *built = false;
  if (warning) warning->clear();
  struct stat st {};
  if (!file.empty() && ::stat(file.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode))
      throw InputError("look-up table '" + file + "' is a directory, not a file");
    detail::checkReplaceableFile(file, "look-up table");
    std::string reason;
    try {
      LookupTable t = LookupTable::load(file, arm);
      if (!(std::abs(t.cubeSize() - cube_size_m) <= 1e-12 * cube_size_m)) {
        reason = "look-up table '" + file + "': cube size " + std::to_string(t.cubeSize()) +
                 " m, not the requested " + std::to_string(cube_size_m) + " m";
      } else if (samples > 0 && !accept_any_samples && t.samplesPerCoordinate() != samples) {
        reason = "look-up table '" + file + "': " + std::to_string(t.samplesPerCoordinate()) +
                 " samples per coordinate, not the requested " + std::to_string(samples);
      } else {
        return t;
      }
    } catch (const InputError& e) {
      reason = e.what();
    }
    if (warning) *warning = reason + "; rebuilt and replaced";
  }
  LookupTable t = LookupTable::build(arm, samples > 0 ? samples : kPaperSamplesPerCoordinate,
                                     cube_size_m, threads);
  if (!file.empty()) t.save(file);
  if (built) *built = true;
  return t;
}

}  // namespace continuum
