// Writes the binary seeds of the cache-file harnesses into DIR (tests/fuzz/corpus/):
// a small BF table (m = 3, 5 cm cubes) and a reachability map on the 25 cm grid.
//   fuzz_make_seeds DIR
#include <cstdio>
#include <string>

#include "continuum/planning/lookup_table.hpp"
#include "continuum/workspace/reachability.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const continuum::ArmModel arm;
  continuum::LookupTable::build(arm, 3, 0.05, 1).save(dir + "/lookup_table/m3_c0.05.lut");
  continuum::LookupTable::build(arm, 2, 0.2, 1).save(dir + "/lookup_table/m2_c0.2.lut");
  continuum::ReachabilityOptions o;
  o.samples = 2000;
  o.threads = 1;
  continuum::ReachabilityMap::build(arm, continuum::WorkspaceGrid(0.25), o)
      .save(dir + "/reachability_map/c0.25.bin");
  return 0;
}
