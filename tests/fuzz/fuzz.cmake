# libFuzzer targets (VIBROSWEEP_FUZZ: clang with libFuzzer; tools/test --sanitize builds them under ASan + UBSan) and a
# short run of each on its committed seed corpus in CTest (tools/fuzz), so that a regression shows in the suite: a
# fixed count from a fixed seed, the same inputs every time. The HDF5 targets replay their seeds only (0 runs):
# libhdf5 1.10.8 crashes or hangs inside itself within seconds of mutation (docs/reliability.md).
if(VIBROSWEEP_FUZZ)
  foreach(spec config:20000 set:20000 grid:20000 modal_file:0 sweep_file:0)
    string(REPLACE ":" ";" spec ${spec})
    list(GET spec 0 name)
    list(GET spec 1 runs)
    add_executable(fuzz_${name} tests/fuzz/fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE vibrosweep_core)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz_${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/fuzz --runs ${runs}
                                       $<TARGET_FILE:fuzz_${name}> ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/corpus/${name}
                                       -seed=1 -timeout=10)
    set_tests_properties(fuzz_${name} PROPERTIES TIMEOUT 120 LABELS fuzz)
  endforeach()
endif()
