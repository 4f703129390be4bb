# Read by ctest (tests/CMakeLists.txt adds it after the discovered tests): the longest tests'
# approximate seconds, so that `ctest -j` starts them first and no long test is left to run
# alone at the end. A fresh build has no Testing/Temporary/CTestCostData.txt, so without this
# list ctest starts the tests in file order. Figures: a Release ctest -j2 run at 816abeb on the
# shared machine (load average 2-10); only their order matters. A name that no longer exists
# is ignored; tests not listed cost 0 (run after these, in file order).
set(continuum_test_costs
  Reproduce.QuickRunProducesTheWholeTable 125
  ViewPage.InChromium 62
  TraceGuarantee.NoPenetrationAtOrBetweenRowsForEveryPlanner 25
  Reproduce.SeedsAndRobustnessColumn 25
  TraceGuarantee.TheCliKeepsTheGuaranteeToo 18
  Reproduce.MissingGnuplotOnlyWarns 18
  Reproduce.BadInputInAWorkerThreadIsExitTwo 16
  TracingTube.EveryPlannerTracesRandomShapesWithinTheTube 15
  TraceGuarantee.AnytimeRoundsOnlyImproveTheTwoRoundsAndKeepIt 15
  TraceGuarantee.AVertexOnlyRoadCutsThroughSpheres 12
  ViewCli.ReproduceWritesOnePagePerScenario 10
  TraceGuarantee.TheDetourSearchesKeepItWhenTheyFinishOrReplaceTheLayeredStage 9
  TraceGuarantee.GoalJumpsKeepIt 7
  TraceGuarantee.EveryReportedPathIsCheckedFasterThanTheLastAndTheLastIsReturned 7
  HardeningCli.DamagedReachabilityCacheIsRebuiltWithAWarningAndTheSamePlan 7
  TraceGuarantee.ParallelAnytimeRoundsStopAtTheLimitAndKeepIt 6
  TraceCli.UnreachableWaypointIsExitThreeAndWritesNothing 6
  TraceCli.PlansAScenarioAndWritesAValidTrajectory 6
  TraceCli.RetimeWritesThePlanRetimed 5
  ReproduceExperiment.IdenticalTrajectoriesAreValidatedOnce 5
  OmplCitizenship.RunsDifferAndFollowOmplsRngSeed 5
  Validation.InterpolatingSearchAgreesWithBisectionInFewerSimulations 4
  ReproduceExperiment.ResultDoesNotDependOnTheThreadCount 4
  OmplCubePlanners.WithATimeObjectiveSolveKeepsImprovingUntilTheLimit 4
  OmplCubePlanners.SolveReturnsWithinItsTimeBudgetOnALongTrace 4
  OmplCubePlanners.AllThreeSolveTheSeedObstacleTrialThroughSimpleSetup 4
  ReproduceExperiment.RetimedColumns 3
  ReproduceExperiment.ProgressReportsEveryCellAndValidation 3
  ReproduceExperiment.CellsStatusesAndSummariesAgreeWithTheRuns 3
  Reachability.IkConfirmationAddsOnlyTrulyReachableCubes 3
  OmplCubePlanners.BruteForceSolvesTheObstacleProblem 3
  OmplCitizenship.EveryImprovedSolutionIsAddedWhenFoundWithItsCost 3
  HardeningCli.UnwritableCacheOrFullDiskIsBadInputAndLeavesNoPartialFile 3
  GoalConfiguration.NoBruteForceSearchBeatsItByMoreThanATenthOfAMillimetre 3)
while(continuum_test_costs)
  list(POP_FRONT continuum_test_costs name cost)
  set_tests_properties(${name} PROPERTIES COST ${cost})
endwhile()
