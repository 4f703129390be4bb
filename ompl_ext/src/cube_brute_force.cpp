#include "continuum_ompl/cube_brute_force.hpp"

#include <ompl/util/Console.h>
#include <cmath>
#include <fstream>

#include "continuum/common/error.hpp"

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
      throw continuum::InputError(getName() +
                                  ": the look-up table's cube size differs from cube_size");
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
  // The library's one cache rule: a file that fits is used (any m), one that does not is
  // rebuilt and replaced with a warning (OMPL's log).
  std::string warning;
  table_ = std::make_shared<const continuum::LookupTable>(
      continuum::loadOrBuildLookupTable(table_file_, arm(), samples_per_coordinate_, cube_size_m_,
                                        threads_, nullptr, &warning, true));
  if (!warning.empty()) OMPL_WARN("%s: %s", getName().c_str(), warning.c_str());
  samples_per_coordinate_ = table_->samplesPerCoordinate();
  return table_;
}

void CubeBruteForce::configureRoad(continuum::TraceOptions& options,
                                   std::shared_ptr<const continuum::ReachabilityMap>& /*reach*/,
                                   std::shared_ptr<const continuum::LookupTable>& table) {
  options.planner.kind = continuum::PlannerKind::BruteForce;
  options.planner.bf_neighbourhood = neighbourhood_;
  table = lookupTable();
}

}  // namespace continuum_ompl
