add_executable(tangle_bench bench_collision.cpp bench_roadmap.cpp bench_robot.cpp bench_arm.cpp bench_manipulation.cpp)
target_link_libraries(tangle_bench PRIVATE tangle::tangle benchmark::benchmark_main tangle_options)
target_compile_definitions(tangle_bench PRIVATE TANGLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
