find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(tangle_tests
  geometry/test_geometry.cpp
  collision/test_collision_world.cpp
  collision/test_ring_plate_contact.cpp
  scene/test_scene.cpp
  scene/test_bad_input.cpp
  scene/test_bad_files.cpp
  scene/test_fuzz_regressions.cpp
  scene/test_catalog.cpp
  object_planning/test_roadmap.cpp
  object_planning/test_roadmap_prune.cpp
  object_planning/test_ring_threading.cpp
  object_planning/test_passage_samplers.cpp
  robot/test_robot.cpp
  robot/test_robot_collision.cpp
  arm_planning/test_arm_planner.cpp
  manipulation/test_grasps.cpp
  manipulation/test_changed_scenes.cpp
  manipulation/test_own_task.cpp
  manipulation/test_placement.cpp
  manipulation/test_put_down.cpp
  manipulation/test_follow.cpp
  manipulation/test_take_over_steps.cpp
  manipulation/test_failure.cpp
  manipulation/test_settings_table.cpp
  manipulation/test_planning_stages.cpp
  manipulation/test_search.cpp
  manipulation/test_plan_problems.cpp
  manipulation/test_replan.cpp
  benchmark/test_bench_report.cpp
  viewer/test_viewer.cpp
  trajectory/test_time_parameterization.cpp
)
# fcl: the collision tests compare the FCL backend with fcl::collide itself.
target_link_libraries(tangle_tests PRIVATE tangle::tangle GTest::gtest_main PkgConfig::httplib fcl tangle_options)
target_compile_definitions(tangle_tests PRIVATE TANGLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TANGLE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data" TANGLE_CLI="$<TARGET_FILE:tangle_cli>")
add_dependencies(tangle_tests tangle_cli)  # the determinism test runs the command line
gtest_discover_tests(tangle_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

# The validator's tests share one planned TakeOut (a static in the file): one process plans it
# once for all of them, instead of once a test (under ASan that was ~35 s a test).
add_executable(tangle_validator_tests validation/test_validator.cpp)
target_link_libraries(tangle_validator_tests PRIVATE tangle::tangle GTest::gtest_main tangle_options)
target_compile_definitions(tangle_validator_tests PRIVATE TANGLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME Validator COMMAND tangle_validator_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# COST: the longest single test; started first, it runs beside the many short ones.
set_tests_properties(Validator PROPERTIES TIMEOUT 1800 COST 1000)

# Same seed, same plan: each test plans twice through the command line and compares the files.
# Run alone: under the sanitizers and beside the browser test a plan once crossed one of the
# planners' time-based safety nets, and a run that reaches a time limit may differ.
add_executable(tangle_determinism_tests manipulation/test_determinism.cpp)
target_link_libraries(tangle_determinism_tests PRIVATE tangle::tangle GTest::gtest_main tangle_options)
target_compile_definitions(tangle_determinism_tests PRIVATE TANGLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TANGLE_CLI="$<TARGET_FILE:tangle_cli>")
add_dependencies(tangle_determinism_tests tangle_cli)
gtest_discover_tests(tangle_determinism_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                     PROPERTIES RUN_SERIAL TRUE)

# The viewer in a real browser (Chromium + playwright-core, installed by scripts/setup.sh
# --browser; the Makefile's test target runs it). Screenshots land in tests/browser/.
find_program(TANGLE_NODE node)
if(TANGLE_NODE)
  add_test(NAME viewer_browser
           COMMAND ${TANGLE_NODE} tests/browser.test.mjs --tangle $<TARGET_FILE:tangle_cli> --out ${CMAKE_CURRENT_BINARY_DIR}/browser
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/web)
  set_tests_properties(viewer_browser PROPERTIES TIMEOUT 900)
endif()
