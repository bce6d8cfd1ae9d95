# GPU tests and throughput benchmark (docs/gpu.md), built with the CUDA backend. The tests skip without a device, so
# CTest stays green on machines without a GPU; tools/gpu-check sets VIBROSWEEP_REQUIRE_GPU=1 to make that a failure.
if(VIBROSWEEP_CUDA)
  add_executable(vibrosweep_gpu_tests tests/gpu/test_gpu_backend.cpp tests/support/cli_runner.cpp
                                      tests/support/lane_fixtures.cpp)
  target_include_directories(vibrosweep_gpu_tests PRIVATE tests)
  target_link_libraries(vibrosweep_gpu_tests PRIVATE vibrosweep_core GTest::gtest_main)
  target_compile_definitions(vibrosweep_gpu_tests PRIVATE VIBROSWEEP_CLI="$<TARGET_FILE:vibrosweep>")
  add_dependencies(vibrosweep_gpu_tests vibrosweep)
  gtest_discover_tests(vibrosweep_gpu_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gpu)

  add_executable(vibrosweep_gpu_bench bench/gpu/bench_gpu.cpp)
  target_link_libraries(vibrosweep_gpu_bench PRIVATE vibrosweep_core)
endif()
