#include "continuum/workspace/reachability.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <sys/stat.h>

#include "common/parallel.hpp"
#include "continuum/common/error.hpp"
#include "continuum/common/random.hpp"
#include "continuum/io/file_io.hpp"
#include "continuum/model/feasible_set.hpp"
#include "continuum/model/inverse_kinematics.hpp"
#include "continuum/model/kinematics.hpp"
#include "io/cache_file.hpp"

namespace continuum {

namespace {

constexpr std::uint64_t kChunkSamples = 1 << 15;
constexpr char kMagic[8] = {'C', 'R', 'M', 'A', 'P', '\0', '\0', '\0'};
// Version 1 was the unchecked layout of before (magic "CRMAP001"); 2 is cache_file.hpp's.
constexpr std::uint32_t kFormatVersion = 2;

}  // namespace

Configuration symmetricConfiguration(const ArmModel& arm, const Configuration& q,
                                     int rotation_steps, bool mirror) {
  const double r = arm.actuatorOffset();
  const double s3 = std::sqrt(3.0);
  const double angle = rotation_steps * M_PI / 3.0;
  const double c = std::cos(angle), s = std::sin(angle);
  Configuration out;
  for (int i = 0; i < kSectionCount; ++i) {
    const double l2 = q[2 * i], l3 = q[2 * i + 1];
    double u = (l2 + l3) / r;
    double v = (l3 - l2) / (s3 * r);
    if (mirror) v = -v;
    const double u2 = c * u - s * v;
    const double v2 = s * u + c * v;
    out[2 * i] = r * (u2 - s3 * v2) / 2.0;
    out[2 * i + 1] = r * (u2 + s3 * v2) / 2.0;
  }
  return out;
}

bool confirmCubeByIk(const ArmModel& arm, const WorkspaceGrid& grid, const CubeIndex& cube,
                     std::uint64_t seed, int attempts, double tolerance_fraction,
                     Configuration* q) {
  if (attempts < 1) throw InputError("IK confirmation: attempts must be >= 1");
  if (!(tolerance_fraction > 0.0 && tolerance_fraction < 0.5)) {
    throw InputError("IK confirmation: tolerance fraction must lie in (0, 0.5)");
  }
  IkOptions ik;
  ik.tolerance_m = tolerance_fraction * grid.cubeSize();
  Rng rng(childSeed(seed ^ 0x5EEDB0DE5ull, CubeIndexHash()(cube)));
  const IkResult result = solveIkRandomRestarts(arm, grid.centre(cube), rng, attempts, ik);
  const bool ok = result.converged() && grid.contains(cube, result.tip);
  if (ok && q != nullptr) *q = result.q;
  return ok;
}

namespace {

void checkOptions(const ReachabilityOptions& options, const ArmModel& arm,
                  const WorkspaceGrid& grid) {
  if (options.samples == 0) throw InputError("reachability: samples must be > 0");
  if (options.threads < 0) throw InputError("reachability: threads must be >= 0");
  if (options.ik_attempts < 1) throw InputError("reachability: ik_attempts must be >= 1");
  if (!(options.ik_tolerance_fraction > 0.0 && options.ik_tolerance_fraction < 0.5)) {
    throw InputError("reachability: ik_tolerance_fraction must lie in (0, 0.5)");
  }
  // A count per cube of the arm's box on every thread: refuse grids too fine to hold in memory
  // (checked in floating point, before any integer cube index could overflow).
  const double per_axis = 2.0 * arm.totalLength() / grid.cubeSize() + 4.0;
  if (!(per_axis * per_axis * per_axis <= static_cast<double>(std::size_t{1} << 27))) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "reachability: cube size %g m is too small: the arm's box would have %.3g cubes "
                  "(at most 2^27, about 3.3 mm cubes)",
                  grid.cubeSize(), per_axis * per_axis * per_axis);
    throw InputError(text);
  }
}

// Tips of options.samples random feasible configurations (and their symmetric images) counted
// per cube of @p full, in chunks of seeded samples: the counts do not depend on the threads.
std::vector<std::uint32_t> sampleTipCounts(const ArmModel& arm, const WorkspaceGrid& grid,
                                           const CubeBox& full, const ReachabilityOptions& options,
                                           int threads) {
  // The 12 images of a tip: Rz(k 60 deg) and Rz(k 60 deg) * mirror(y); z is unchanged.
  const int images = options.use_symmetry ? 12 : 1;
  std::vector<Eigen::Matrix2d> transforms;
  for (int k = 0; k < 6; ++k) {
    const double c = std::cos(k * M_PI / 3.0), s = std::sin(k * M_PI / 3.0);
    Eigen::Matrix2d rz;
    rz << c, -s, s, c;
    transforms.push_back(rz);
    transforms.push_back(rz * Eigen::Vector2d(1, -1).asDiagonal());
  }
  const std::uint64_t chunks = (options.samples + kChunkSamples - 1) / kChunkSamples;
  std::vector<std::vector<std::uint32_t>> per_thread(threads,
                                                     std::vector<std::uint32_t>(full.size(), 0));
  detail::parallelForWorker(chunks, threads, [&](std::size_t chunk, int thread) {
    Rng rng(childSeed(options.seed, chunk));
    std::vector<std::uint32_t>& counts = per_thread[thread];
    const std::uint64_t begin = chunk * kChunkSamples;
    const std::uint64_t end = std::min<std::uint64_t>(options.samples, begin + kChunkSamples);
    for (std::uint64_t n = begin; n < end; ++n) {
      const Vector3 tip = tipPosition(arm, sampleFeasible(arm.lengthLimit(), rng));
      const Eigen::Vector2d xy = tip.head<2>();
      for (int m = 0; m < images; ++m) {
        const Eigen::Vector2d image = transforms[m] * xy;
        const CubeIndex c = grid.cubeOf(Vector3(image.x(), image.y(), tip.z()));
        if (full.contains(c)) ++counts[full.linear(c)];
      }
    }
  });
  std::vector<std::uint32_t> counts = std::move(per_thread[0]);
  for (int t = 1; t < threads; ++t) {
    for (std::size_t n = 0; n < counts.size(); ++n) counts[n] += per_thread[t][n];
  }
  return counts;
}

}  // namespace

ReachabilityMap ReachabilityMap::build(const ArmModel& arm, const WorkspaceGrid& grid,
                                       const ReachabilityOptions& options) {
  checkOptions(options, arm, grid);
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = detail::resolveThreads(options.threads);
  ReachabilityMap map(grid);
  map.options_ = options;
  map.arm_key_[0] = arm.sectionLength();
  map.arm_key_[1] = arm.actuatorOffset();
  map.arm_key_[2] = arm.lengthLimit();
  // Every tip lies within the arm's length of the base.
  const double reach = arm.totalLength();
  const CubeBox full =
      grid.boxCovering(Vector3::Constant(-reach), Vector3::Constant(reach)).grown(1);
  const std::vector<std::uint32_t> counts = sampleTipCounts(arm, grid, full, options, threads);

  // Tight box around the sampled cubes, one cube of border for the IK-confirmed ones.
  CubeBox tight;
  for (std::size_t n = 0; n < counts.size(); ++n) {
    if (counts[n] > 0) tight = tight.expandedToInclude(full.fromLinear(n));
  }
  map.box_ = tight.grown(1);
  map.counts_.assign(map.box_.size(), 0);
  map.ik_flag_.assign(map.box_.size(), 0);
  for (std::size_t n = 0; n < map.counts_.size(); ++n) {
    const CubeIndex c = map.box_.fromLinear(n);
    if (full.contains(c)) map.counts_[n] = counts[full.linear(c)];
  }
  map.binned_tips_ = options.samples * static_cast<std::uint64_t>(options.use_symmetry ? 12 : 1);
  if (options.confirm_border_by_ik) map.confirmBorderByIk(arm, threads);
  map.recount();
  map.build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return map;
}

void ReachabilityMap::confirmBorderByIk(const ArmModel& arm, int threads) {
  std::vector<std::size_t> candidates;
  for (std::size_t n = 0; n < counts_.size(); ++n) {
    if (counts_[n] > 0) continue;
    const CubeIndex c = box_.fromLinear(n);
    for (const CubeIndex& nb : neighbours(c, Connectivity::Full26)) {
      if (box_.contains(nb) && counts_[box_.linear(nb)] > 0) {
        candidates.push_back(n);
        break;
      }
    }
  }
  std::vector<std::uint8_t> confirmed(candidates.size(), 0);
  detail::parallelFor(candidates.size(), threads, [&](std::size_t item) {
    confirmed[item] = confirmCubeByIk(arm, grid_, box_.fromLinear(candidates[item]), options_.seed,
                                      options_.ik_attempts, options_.ik_tolerance_fraction);
  });
  for (std::size_t item = 0; item < candidates.size(); ++item) {
    ik_flag_[candidates[item]] = confirmed[item];
  }
}

void ReachabilityMap::recount() {
  reachable_count_ = 0;
  ik_confirmed_count_ = 0;
  for (std::size_t n = 0; n < counts_.size(); ++n) {
    if (counts_[n] > 0 || ik_flag_[n]) ++reachable_count_;
    if (counts_[n] == 0 && ik_flag_[n]) ++ik_confirmed_count_;
  }
}

bool ReachabilityMap::reachable(const CubeIndex& c) const {
  if (!box_.contains(c)) return false;
  const std::size_t n = box_.linear(c);
  return counts_[n] > 0 || ik_flag_[n] != 0;
}

std::uint32_t ReachabilityMap::sampleCount(const CubeIndex& c) const {
  return box_.contains(c) ? counts_[box_.linear(c)] : 0;
}

bool ReachabilityMap::confirmedByIk(const CubeIndex& c) const {
  return box_.contains(c) && counts_[box_.linear(c)] == 0 && ik_flag_[box_.linear(c)] != 0;
}

double ReachabilityMap::relativeRedundancy(const CubeIndex& c) const {
  if (reachable_count_ == 0) return 0.0;
  const double mean = static_cast<double>(binned_tips_) / static_cast<double>(reachable_count_);
  return sampleCount(c) / mean;
}

void ReachabilityMap::save(const std::string& file) const {
  detail::ParamWriter params;
  params.f64(grid_.cubeSize());
  for (int a = 0; a < 3; ++a) params.f64(grid_.origin()[a]);
  for (double v : arm_key_) params.f64(v);
  params.u64(options_.samples);
  params.u64(options_.seed);
  params.u8(static_cast<std::uint8_t>((options_.use_symmetry ? 1 : 0) |
                                      (options_.confirm_border_by_ik ? 2 : 0)));
  params.i32(options_.ik_attempts);
  params.f64(options_.ik_tolerance_fraction);
  params.u64(binned_tips_);
  for (int v : {box_.lo.i, box_.lo.j, box_.lo.k, box_.hi.i, box_.hi.j, box_.hi.k}) params.i32(v);
  detail::writeCacheFile(file, "reachability map", kMagic, kFormatVersion, params.bytes(),
                         {{counts_.data(), sizeof(std::uint32_t), counts_.size()},
                          {ik_flag_.data(), 1, ik_flag_.size()}});
}

ReachabilityMap ReachabilityMap::load(const std::string& file, const ArmModel& arm,
                                      const WorkspaceGrid& grid) {
  detail::CacheFileReader in(file, "reachability map", kMagic, kFormatVersion);
  const std::string& where = in.where();
  detail::ParamReader params(in.params(), where);
  ReachabilityMap map(grid);
  const double size = params.f64();
  Vector3 origin;
  for (int a = 0; a < 3; ++a) origin[a] = params.f64();
  for (double& v : map.arm_key_) v = params.f64();
  if (size != grid.cubeSize() || origin != grid.origin()) {
    throw InputError(where + "built for another grid (cube size " + std::to_string(size) + " m)");
  }
  if (map.arm_key_[0] != arm.sectionLength() || map.arm_key_[1] != arm.actuatorOffset() ||
      map.arm_key_[2] != arm.lengthLimit()) {
    throw InputError(where + "built for another arm");
  }
  map.options_.samples = params.u64();
  map.options_.seed = params.u64();
  const std::uint8_t flags = params.u8();
  map.options_.use_symmetry = (flags & 1) != 0;
  map.options_.confirm_border_by_ik = (flags & 2) != 0;
  map.options_.ik_attempts = params.i32();
  map.options_.ik_tolerance_fraction = params.f64();
  map.binned_tips_ = params.u64();
  int b[6];
  for (int& v : b) v = params.i32();
  params.expectEnd();
  for (int a = 0; a < 3; ++a) {
    if (b[a] > b[a + 3] + 1 || b[a] < -(1 << 24) || b[a + 3] > (1 << 24)) {
      throw InputError(where + "implausible cube box");
    }
  }
  map.box_ = CubeBox{{b[0], b[1], b[2]}, {b[3], b[4], b[5]}};
  const std::uint64_t cells = static_cast<std::uint64_t>(b[3] - b[0] + 1) *
                              static_cast<std::uint64_t>(b[4] - b[1] + 1) *
                              static_cast<std::uint64_t>(b[5] - b[2] + 1);
  // The file size was checked against the header, so the arrays fit in what the file holds.
  if (cells * (sizeof(std::uint32_t) + 1) != in.payloadBytes()) {
    throw InputError(where + "payload size disagrees with the cube box");
  }
  map.counts_.resize(cells);
  map.ik_flag_.resize(cells);
  in.readPayload({{map.counts_.data(), sizeof(std::uint32_t), map.counts_.size()},
                  {map.ik_flag_.data(), 1, map.ik_flag_.size()}});
  std::uint64_t total = 0;
  for (std::uint32_t c : map.counts_) total += c;
  if (total > map.binned_tips_) throw InputError(where + "sample counts disagree with the header");
  map.recount();
  return map;
}

ReachabilityMap ReachabilityMap::loadOrBuild(const std::string& file, const ArmModel& arm,
                                             const WorkspaceGrid& grid,
                                             const ReachabilityOptions& options,
                                             std::string* warning) {
  if (warning != nullptr) warning->clear();
  if (!file.empty()) {
    struct stat st {};
    if (::stat(file.c_str(), &st) == 0) {
      if (S_ISDIR(st.st_mode))
        throw InputError("reachability map '" + file + "' is a directory, not a file");
      detail::checkReplaceableFile(file, "reachability map");
      std::string reason;
      try {
        ReachabilityMap map = load(file, arm, grid);
        const ReachabilityOptions& o = map.options();
        if (o.samples == options.samples && o.seed == options.seed &&
            o.use_symmetry == options.use_symmetry &&
            o.confirm_border_by_ik == options.confirm_border_by_ik &&
            o.ik_attempts == options.ik_attempts &&
            o.ik_tolerance_fraction == options.ik_tolerance_fraction) {
          return map;
        }
        reason = "reachability map '" + file + "': built with other sampling options";
      } catch (const InputError& e) {
        reason = e.what();
      }
      if (warning != nullptr) *warning = reason + "; rebuilt and replaced";
    }
  }
  ReachabilityMap map = build(arm, grid, options);
  if (!file.empty()) map.save(file);
  return map;
}

}  // namespace continuum
