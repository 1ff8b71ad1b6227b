add_executable(tangle_cli main.cpp problems_command.cpp scene_commands.cpp roadmap_commands.cpp bench_commands.cpp robot_commands.cpp plan_commands.cpp demo_command.cpp serve_command.cpp)
set_target_properties(tangle_cli PROPERTIES OUTPUT_NAME tangle RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(tangle_cli PRIVATE tangle::tangle CLI11::CLI11 tangle_options)
