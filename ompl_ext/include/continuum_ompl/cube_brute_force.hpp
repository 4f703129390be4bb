/// @file cube_brute_force.hpp
/// The brute-force planner of the seed's reference [6] (BF, seed Sec. III-C) as an OMPL planner.
#pragma once

#include <memory>
#include <string>

#include "continuum/planning/lookup_table.hpp"
#include "continuum_ompl/cube_planner.hpp"

namespace continuum_ompl {

/// BF: the C-space enumerated on a grid (continuum::LookupTable), binned into cubes; the cube
/// path uses only cubes holding table configurations; layer k = the valid table configurations
/// in cube k, joined to those of layer k - 1 whose grid coordinates differ by at most
/// "bf_neighbourhood" steps in every coordinate; then the layered-graph search (CubePlannerBase).
///
/// Extra parameters: bf_table_file (load the table from / save it to this file; "" = build in
/// memory), bf_samples_per_coordinate (m in [2, 46]; the table has about (3/4 m^2)^3
/// configurations), bf_neighbourhood (>= 1). configurations_per_cube is not used (the table
/// decides). The table is built on the first solve (or set with setLookupTable) and kept
/// across clear(); rebuilt when the cube size or m changes.
///
/// Thread-safety: as CubePlannerBase. The table is immutable and may be shared between planners.
class CubeBruteForce : public CubePlannerBase {
 public:
  explicit CubeBruteForce(const ompl::base::SpaceInformationPtr& si);

  void setTableFile(const std::string& file);
  std::string getTableFile() const { return table_file_; }
  void setSamplesPerCoordinate(int m);
  int getSamplesPerCoordinate() const { return samples_per_coordinate_; }
  void setNeighbourhood(int steps);
  int getNeighbourhood() const { return neighbourhood_; }

  /// Uses @p table (its cube size must equal getCubeSize(), its arm this space's arm; else
  /// InputError). Null: build or load on demand again.
  void setLookupTable(std::shared_ptr<const continuum::LookupTable> table);
  /// The table for the current settings (built, loaded or the one set).
  std::shared_ptr<const continuum::LookupTable> lookupTable();

 protected:
  void prepare() override { lookupTable(); }
  /// The look-up table with this planner's neighbourhood.
  void configureRoad(continuum::TraceOptions& options,
                     std::shared_ptr<const continuum::ReachabilityMap>& reach,
                     std::shared_ptr<const continuum::LookupTable>& table) override;

 private:
  std::string table_file_;
  int samples_per_coordinate_ = 17;
  int neighbourhood_ = 1;
  std::shared_ptr<const continuum::LookupTable> table_;
};

}  // namespace continuum_ompl
