#include "continuum/reachability.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "continuum/error.hpp"
#include "continuum/feasible_set.hpp"
#include "continuum/file_io.hpp"
#include "continuum/inverse_kinematics.hpp"
#include "continuum/kinematics.hpp"
#include "continuum/random.hpp"

namespace continuum {

namespace {

constexpr std::uint64_t kChunkSamples = 1 << 15;
constexpr char kMagic[8] = {'C', 'R', 'M', 'A', 'P', '0', '0', '1'};

int resolveThreads(int threads) {
  if (threads > 0) return threads;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

// Runs body(item) for item in [0, count) on @p threads workers (dynamic scheduling).
template <typename Body>
void parallelFor(std::size_t count, int threads, const Body& body) {
  std::atomic<std::size_t> next{0};
  auto worker = [&](int thread) {
    for (std::size_t item = next++; item < count; item = next++) body(item, thread);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& thread : pool) thread.join();
}

template <typename T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
void get(std::istream& in, T& value, const std::string& file) {
  if (!in.read(reinterpret_cast<char*>(&value), sizeof(T))) {
    throw InputError("'" + file + "': truncated reachability map");
  }
}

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

ReachabilityMap ReachabilityMap::build(const ArmModel& arm, const WorkspaceGrid& grid,
                                       const ReachabilityOptions& options) {
  if (options.samples == 0) throw InputError("reachability: samples must be > 0");
  if (options.threads < 0) throw InputError("reachability: threads must be >= 0");
  if (options.ik_attempts < 1) throw InputError("reachability: ik_attempts must be >= 1");
  if (!(options.ik_tolerance_fraction > 0.0 && options.ik_tolerance_fraction < 0.5)) {
    throw InputError("reachability: ik_tolerance_fraction must lie in (0, 0.5)");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const int threads = resolveThreads(options.threads);
  ReachabilityMap map(grid);
  map.options_ = options;
  map.arm_key_[0] = arm.sectionLength();
  map.arm_key_[1] = arm.actuatorOffset();
  map.arm_key_[2] = arm.lengthLimit();

  // Every tip lies within the arm's length of the base.
  const double reach = arm.totalLength();
  const CubeBox full =
      grid.boxCovering(Vector3::Constant(-reach), Vector3::Constant(reach)).grown(1);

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
  parallelFor(chunks, threads, [&](std::size_t chunk, int thread) {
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
  per_thread.clear();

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
  map.binned_tips_ = options.samples * static_cast<std::uint64_t>(images);

  if (options.confirm_border_by_ik) {
    std::vector<std::size_t> candidates;
    for (std::size_t n = 0; n < map.counts_.size(); ++n) {
      if (map.counts_[n] > 0) continue;
      const CubeIndex c = map.box_.fromLinear(n);
      for (const CubeIndex& nb : neighbours(c, Connectivity::Full26)) {
        if (map.box_.contains(nb) && map.counts_[map.box_.linear(nb)] > 0) {
          candidates.push_back(n);
          break;
        }
      }
    }
    std::vector<std::uint8_t> confirmed(candidates.size(), 0);
    parallelFor(candidates.size(), threads, [&](std::size_t item, int) {
      confirmed[item] =
          confirmCubeByIk(arm, grid, map.box_.fromLinear(candidates[item]), options.seed,
                          options.ik_attempts, options.ik_tolerance_fraction);
    });
    for (std::size_t item = 0; item < candidates.size(); ++item) {
      map.ik_flag_[candidates[item]] = confirmed[item];
    }
  }
  map.recount();
  map.build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return map;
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
  std::string out;
  out.append(kMagic, sizeof(kMagic));
  put(out, grid_.cubeSize());
  for (int a = 0; a < 3; ++a) put(out, grid_.origin()[a]);
  for (double v : arm_key_) put(out, v);
  put(out, options_.samples);
  put(out, options_.seed);
  const std::uint8_t flags = static_cast<std::uint8_t>((options_.use_symmetry ? 1 : 0) |
                                                       (options_.confirm_border_by_ik ? 2 : 0));
  put(out, flags);
  put(out, options_.ik_attempts);
  put(out, options_.ik_tolerance_fraction);
  put(out, binned_tips_);
  for (int v : {box_.lo.i, box_.lo.j, box_.lo.k, box_.hi.i, box_.hi.j, box_.hi.k}) put(out, v);
  out.append(reinterpret_cast<const char*>(counts_.data()), counts_.size() * sizeof(std::uint32_t));
  out.append(reinterpret_cast<const char*>(ik_flag_.data()), ik_flag_.size());
  writeFileAtomically(file, out);
}

ReachabilityMap ReachabilityMap::load(const std::string& file, const ArmModel& arm,
                                      const WorkspaceGrid& grid) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("cannot open reachability map '" + file + "'");
  char magic[sizeof(kMagic)];
  if (!in.read(magic, sizeof(magic)) || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    throw InputError("'" + file + "' is not a reachability map");
  }
  ReachabilityMap map(grid);
  double size = 0.0;
  Vector3 origin;
  get(in, size, file);
  for (int a = 0; a < 3; ++a) get(in, origin[a], file);
  for (double& v : map.arm_key_) get(in, v, file);
  if (size != grid.cubeSize() || origin != grid.origin()) {
    throw InputError("'" + file + "' was built for another grid (cube size " +
                     std::to_string(size) + " m)");
  }
  if (map.arm_key_[0] != arm.sectionLength() || map.arm_key_[1] != arm.actuatorOffset() ||
      map.arm_key_[2] != arm.lengthLimit()) {
    throw InputError("'" + file + "' was built for another arm");
  }
  std::uint8_t flags = 0;
  get(in, map.options_.samples, file);
  get(in, map.options_.seed, file);
  get(in, flags, file);
  map.options_.use_symmetry = (flags & 1) != 0;
  map.options_.confirm_border_by_ik = (flags & 2) != 0;
  get(in, map.options_.ik_attempts, file);
  get(in, map.options_.ik_tolerance_fraction, file);
  get(in, map.binned_tips_, file);
  int b[6];
  for (int& v : b) get(in, v, file);
  map.box_ = CubeBox{{b[0], b[1], b[2]}, {b[3], b[4], b[5]}};
  const std::size_t cells = map.box_.size();
  if (cells > (std::size_t{1} << 32)) throw InputError("'" + file + "': implausible map size");
  map.counts_.resize(cells);
  map.ik_flag_.resize(cells);
  if (!in.read(reinterpret_cast<char*>(map.counts_.data()),
               static_cast<std::streamsize>(cells * sizeof(std::uint32_t))) ||
      !in.read(reinterpret_cast<char*>(map.ik_flag_.data()), static_cast<std::streamsize>(cells))) {
    throw InputError("'" + file + "': truncated reachability map");
  }
  if (in.peek() != std::char_traits<char>::eof()) {
    throw InputError("'" + file + "': trailing bytes after the reachability map");
  }
  map.recount();
  return map;
}

ReachabilityMap ReachabilityMap::loadOrBuild(const std::string& file, const ArmModel& arm,
                                             const WorkspaceGrid& grid,
                                             const ReachabilityOptions& options) {
  if (!file.empty()) {
    std::ifstream probe(file, std::ios::binary);
    if (probe) {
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
      } catch (const InputError&) {
        // stale or foreign file: rebuilt below
      }
    }
  }
  ReachabilityMap map = build(arm, grid, options);
  if (!file.empty()) map.save(file);
  return map;
}

}  // namespace continuum
