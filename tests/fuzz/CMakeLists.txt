# libFuzzer targets (scripts/fuzz builds them in build-fuzz/ with clang).
add_executable(swirl_fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(swirl_fuzz_scenario PRIVATE swirl_core swirl_warnings)
target_link_options(swirl_fuzz_scenario PRIVATE -fsanitize=fuzzer)
add_executable(swirl_fuzz_samples fuzz_samples.cpp)
target_link_libraries(swirl_fuzz_samples PRIVATE swirl_wire swirl_warnings)
target_link_options(swirl_fuzz_samples PRIVATE -fsanitize=fuzzer)
