# Programs that use an installed tangle:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-example
# plan_problem: both levels on a bundled problem (or a problem file); own_scene: level 1 on a
# scene file of your own. tangle::core is the planner and validator; tangle::viewer and
# tangle::benchmark are there too, and tangle::tangle is all three.
cmake_minimum_required(VERSION 3.22)
project(tangle_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(tangle REQUIRED)
add_executable(plan_problem plan_problem.cpp)
target_link_libraries(plan_problem PRIVATE tangle::core)
add_executable(own_scene own_scene.cpp)
target_link_libraries(own_scene PRIVATE tangle::core)
