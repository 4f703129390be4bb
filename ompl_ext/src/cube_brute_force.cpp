#include "continuum_ompl/cube_brute_force.hpp"

#include <cmath>
#include <fstream>

#include "continuum/error.hpp"

namespace continuum_ompl {

CubeBruteForce::CubeBruteForce(const ompl::base::SpaceInformationPtr& si)
    : CubePlannerBase(si, "CubeBruteForce") {
  declareParam<std::string>("bf_table_file", this, &CubeBruteForce::setTableFile,
                            &CubeBruteForce::getTableFile);
  declareParam<int>("bf_samples_per_coordinate", this, &CubeBruteForce::setSamplesPerCoordinate,
                    &CubeBruteForce::getSamplesPerCoordinate, "2:1:46");
  declareParam<int>("bf_neighbourhood", this, &CubeBruteForce::setNeighbourhood,
                    &CubeBruteForce::getNeighbourhood, "1:1:10");
}

void CubeBruteForce::setTableFile(const std::string& file) {
  if (file != table_file_) table_.reset();
  table_file_ = file;
}

void CubeBruteForce::setSamplesPerCoordinate(int m) {
  if (m < 2 || m > continuum::LookupTable::kMaxSamplesPerCoordinate) {
    throw continuum::InputError(getName() + ": bf_samples_per_coordinate must be in [2, 46]");
  }
  if (m != samples_per_coordinate_) table_.reset();
  samples_per_coordinate_ = m;
}

void CubeBruteForce::setNeighbourhood(int steps) {
  if (steps < 1) throw continuum::InputError(getName() + ": bf_neighbourhood must be >= 1");
  neighbourhood_ = steps;
}

void CubeBruteForce::setLookupTable(std::shared_ptr<const continuum::LookupTable> table) {
  if (table) {
    if (std::abs(table->cubeSize() - cube_size_m_) > 1e-12) {
      throw continuum::InputError(getName() + ": the look-up table's cube size differs from cube_size");
    }
    if (table->armHash() != continuum::armKinematicsHash(arm())) {
      throw continuum::InputError(getName() + ": the look-up table was built for another arm");
    }
    samples_per_coordinate_ = table->samplesPerCoordinate();
  }
  table_ = std::move(table);
}

std::shared_ptr<const continuum::LookupTable> CubeBruteForce::lookupTable() {
  if (table_ && std::abs(table_->cubeSize() - cube_size_m_) <= 1e-12 &&
      table_->samplesPerCoordinate() == samples_per_coordinate_) {
    return table_;
  }
  if (!table_file_.empty() && std::ifstream(table_file_).good()) {
    auto loaded = std::make_shared<const continuum::LookupTable>(
        continuum::LookupTable::load(table_file_, arm()));
    if (std::abs(loaded->cubeSize() - cube_size_m_) > 1e-12) {
      throw continuum::InputError(getName() + ": the table in " + table_file_ +
                                  " has another cube size than cube_size");
    }
    samples_per_coordinate_ = loaded->samplesPerCoordinate();
    table_ = loaded;
    return table_;
  }
  table_ = std::make_shared<const continuum::LookupTable>(
      continuum::LookupTable::build(arm(), samples_per_coordinate_, cube_size_m_, threads_));
  if (!table_file_.empty()) table_->save(table_file_);
  return table_;
}

continuum::CubeClassifier CubeBruteForce::makeCubeClassifier(const continuum::WorkspaceGrid& grid,
                                                             const continuum::CubeObstacles* obstacles,
                                                             continuum::CubePathOptions& /*options*/) {
  (void)grid;
  std::shared_ptr<const continuum::LookupTable> table = lookupTable();
  return [table, obstacles](const continuum::CubeIndex& c) {
    if (obstacles != nullptr && !obstacles->cubeFree(c)) return continuum::CubeState::InObstacle;
    return table->holdsConfigurations({c.i, c.j, c.k}) ? continuum::CubeState::Usable
                                                       : continuum::CubeState::OutOfReach;
  };
}

std::function<CubeLayersResult()> CubeBruteForce::populationJob(const CubeLayersRequest& request) {
  std::shared_ptr<const continuum::LookupTable> table = lookupTable();
  std::atomic<int>* progress = &progress_layers_;
  const int neighbourhood = neighbourhood_;
  const int threads = threads_;
  return [table, request, neighbourhood, threads, progress] {
    continuum::BruteForceLayers bf = continuum::bruteForceLayers(
        *table, request.cube_centres_m, request.cube_size_m, request.valid, neighbourhood, threads);
    CubeLayersResult result;
    result.layers = std::move(bf.graph.layers);
    result.predecessors = std::move(bf.graph.predecessors);
    for (const auto& layer : result.layers) result.configurations_generated += layer.size();
    *progress = static_cast<int>(result.layers.size());
    return result;
  };
}

}  // namespace continuum_ompl
