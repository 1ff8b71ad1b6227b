# A program that uses an installed tangle:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-example
cmake_minimum_required(VERSION 3.22)
project(tangle_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(tangle REQUIRED)
add_executable(plan_problem plan_problem.cpp)
target_link_libraries(plan_problem PRIVATE tangle::tangle)
