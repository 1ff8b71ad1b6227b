# libFuzzer targets (clang only): configured by `make fuzz`, which builds the library with
# clang, ASan, UBSan and coverage, then runs each target for FUZZ_SECONDS on its corpus.
foreach(target scene roadmap plan robot grasps mesh)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE tangle::tangle tangle_options)
  target_compile_definitions(fuzz_${target} PRIVATE TANGLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
