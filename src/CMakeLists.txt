# Three libraries, one folder per layer; lower layers never include higher ones.
# tangle::core: the planner (levels 1 and 2), the validator, the file formats.
add_library(tangle_core
  tangle/geometry/Pose.cpp
  tangle/geometry/TriangleMesh.cpp
  tangle/geometry/MeshDistance.cpp
  tangle/geometry/ProceduralMeshes.cpp
  tangle/geometry/SplitRing.cpp
  tangle/geometry/HoledPlate.cpp
  tangle/geometry/MeshIO.cpp
  tangle/geometry/MeshSampling.cpp
  tangle/geometry/Support.cpp
  tangle/collision/AllowedCollisionMatrix.cpp
  tangle/collision/FclCollisionWorld.cpp
  tangle/collision/MotionCheck.cpp
  tangle/collision/Shape.cpp
  tangle/collision/ContactTests.cpp
  tangle/collision/ContactPlugins.cpp
  tangle/plugins/split_ring/RingPlateContact.cpp
  tangle/scene/SceneError.cpp
  tangle/scene/YamlReader.cpp
  tangle/scene/Scene.cpp
  tangle/scene/SceneLoader.cpp
  tangle/scene/ShapeReader.cpp
  tangle/scene/ProblemCatalog.cpp
  tangle/object_planning/ObjectSpace.cpp
  tangle/object_planning/Roadmap.cpp
  tangle/object_planning/RoadmapPrune.cpp
  tangle/object_planning/Planners.cpp
  tangle/object_planning/GrowRoadmap.cpp
  tangle/object_planning/RoadmapQuery.cpp
  tangle/object_planning/FitRoadmap.cpp
  tangle/object_planning/KeyConfigurations.cpp
  tangle/object_planning/PathCheck.cpp
  tangle/object_planning/AutoBuilder.cpp
  tangle/object_planning/AutoBuildSettingsTable.cpp
  tangle/object_planning/PassageSamplers.cpp
  tangle/object_planning/SamplingPlugins.cpp
  tangle/plugins/split_ring/RingSampling.cpp
  tangle/plugins/split_ring/RingThreading.cpp
  tangle/robot/RobotModel.cpp
  tangle/robot/InverseKinematics.cpp
  tangle/robot/RobotCollision.cpp
  tangle/arm_planning/ArmPlanner.cpp
  tangle/manipulation/GraspSet.cpp
  tangle/manipulation/GraspGeneration.cpp
  tangle/manipulation/Follow.cpp
  tangle/manipulation/Search.cpp
  tangle/manipulation/ManipulationPlanner.cpp
  tangle/manipulation/Failure.cpp
  tangle/manipulation/Explain.cpp
  tangle/manipulation/SettingsTable.cpp
  tangle/manipulation/detail/ArmMotionCache.cpp
  tangle/manipulation/detail/FollowCache.cpp
  tangle/manipulation/detail/HandoverSpace.cpp
  tangle/manipulation/detail/TakeOverComposer.cpp
  tangle/manipulation/detail/PlanningRun.cpp
  tangle/manipulation/detail/ObjectPathSources.cpp
  tangle/manipulation/detail/GraspSelection.cpp
  tangle/manipulation/detail/PlanCompletion.cpp
  tangle/manipulation/TakeOverSteps.cpp
  tangle/manipulation/RobotPlacement.cpp
  tangle/manipulation/PutDown.cpp
  tangle/manipulation/Replan.cpp
  tangle/plan/Plan.cpp
  tangle/trajectory/TimeParameterization.cpp
  tangle/util/AtomicFile.cpp
  tangle/util/SettingsTable.cpp
  tangle/util/Text.cpp
  tangle/util/DataPaths.cpp
  tangle/validation/PlanRecord.cpp
  tangle/validation/PlanValidator.cpp
  tangle/validation/UrdfKinematics.cpp
  tangle/validation/ReplayCollision.cpp
  tangle/validation/ReplayShapes.cpp
)
add_library(tangle::core ALIAS tangle_core)
target_include_directories(tangle_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
# PUBLIC: what the installed headers include (Eigen, OMPL, nlohmann-json); the rest is private.
target_link_libraries(tangle_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ompl::ompl
  PRIVATE fcl yaml-cpp spdlog::spdlog assimp::assimp urdfdom::urdfdom_model tinyxml2::tinyxml2 ${orocos_kdl_LIBRARIES} tangle_options)

# tangle::viewer: the browser viewer's data and its HTTP server (cpp-httplib, private).
add_library(tangle_viewer tangle/viewer/ViewerData.cpp tangle/viewer/ViewerServer.cpp)
add_library(tangle::viewer ALIAS tangle_viewer)
target_link_libraries(tangle_viewer PUBLIC tangle_core PRIVATE PkgConfig::httplib tangle_options)

# tangle::benchmark: Table I runs and their reports.
add_library(tangle_benchmark tangle/benchmark/PlanBenchmark.cpp)
add_library(tangle::benchmark ALIAS tangle_benchmark)
target_link_libraries(tangle_benchmark PUBLIC tangle_core PRIVATE tangle_options)

# tangle::tangle: all three.
add_library(tangle INTERFACE)
add_library(tangle::tangle ALIAS tangle)
target_link_libraries(tangle INTERFACE tangle_core tangle_viewer tangle_benchmark)
# The data folder when neither $TANGLE_DATA_DIR nor an installed share/tangle is found: the
# source tree (problems/, robots/, web/dist/). Private: nothing outside the library sees it.
include(GNUInstallDirs)
set_source_files_properties(tangle/util/DataPaths.cpp PROPERTIES COMPILE_DEFINITIONS
  "TANGLE_DEFAULT_DATA_DIR=\"${PROJECT_SOURCE_DIR}\";TANGLE_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/tangle\"")
set_source_files_properties(tangle/benchmark/PlanBenchmark.cpp PROPERTIES
  COMPILE_DEFINITIONS "TANGLE_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";TANGLE_VERSION=\"${PROJECT_VERSION}\"")

# Installed as an exported CMake package: find_package(tangle) gives tangle::tangle.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(tangle_core PROPERTIES EXPORT_NAME core)
set_target_properties(tangle_viewer PROPERTIES EXPORT_NAME viewer)
set_target_properties(tangle_benchmark PROPERTIES EXPORT_NAME benchmark)
set_target_properties(tangle PROPERTIES EXPORT_NAME tangle)
target_include_directories(tangle_core PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS tangle_core tangle_viewer tangle_benchmark tangle tangle_options EXPORT tangleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY tangle DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h" PATTERN "YamlReader.h" EXCLUDE PATTERN "ShapeReader.h" EXCLUDE PATTERN "PlanQueue.h" EXCLUDE PATTERN "detail" EXCLUDE)
install(EXPORT tangleTargets NAMESPACE tangle:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tangle)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tangleConfig.cmake.in
  ${PROJECT_BINARY_DIR}/tangleConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tangle)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tangleConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/tangleConfig.cmake ${PROJECT_BINARY_DIR}/tangleConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/tangleOmplTarget.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tangle)
