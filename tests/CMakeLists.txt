find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(tangle_tests
  geometry/test_geometry.cpp
  collision/test_collision_world.cpp
  collision/test_ring_plate_contact.cpp
  scene/test_scene.cpp
  scene/test_bad_input.cpp
  object_planning/test_roadmap.cpp
  robot/test_robot.cpp
  robot/test_robot_collision.cpp
  arm_planning/test_arm_planner.cpp
  manipulation/test_grasps.cpp
  manipulation/test_follow.cpp
  manipulation/test_search.cpp
  manipulation/test_plan_problems.cpp
  validation/test_validator.cpp
  benchmark/test_bench_report.cpp
)
target_link_libraries(tangle_tests PRIVATE tangle::tangle GTest::gtest_main tangle_options)
target_compile_definitions(tangle_tests PRIVATE TANGLE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(tangle_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
