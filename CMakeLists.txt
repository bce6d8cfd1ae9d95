cmake_minimum_required(VERSION 3.25)
project(vibrosweep VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang") # the kernels silence a g++ warning by a name clang does not know
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wno-unknown-warning-option>)
endif()
# Sanitizers for every C++ target (tools/test --sanitize: address,undefined); any undefined behaviour aborts the test.
set(VIBROSWEEP_SANITIZE "" CACHE STRING "comma-separated -fsanitize list for every C++ target, e.g. address,undefined")
if(VIBROSWEEP_SANITIZE)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fsanitize=${VIBROSWEEP_SANITIZE}>
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize-recover=all>
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-omit-frame-pointer>)
  add_link_options(-fsanitize=${VIBROSWEEP_SANITIZE})
  # xsimd's SSE2 exp converts each lane to int64 through a scalar cast (std::copy), NaN lanes included (clang's UBSan:
  # float-cast-overflow); the lane's result is NaN either way. Left out of every file that instantiates that copy.
  set_property(SOURCE kernels/arch_sse2.cpp kernels/exp_sincos_sse2.cpp tests/test_exp_sincos.cpp
               tests/test_batch_events.cpp tests/test_group_steps.cpp APPEND PROPERTY COMPILE_OPTIONS
               -fno-sanitize=float-cast-overflow)
endif()
set(VS_PY_TIMEOUT 300) # the Python tests run the real program: several times slower under the sanitizers
if(VIBROSWEEP_SANITIZE)
  set(VS_PY_TIMEOUT 1200)
endif()
# libFuzzer targets (tests/fuzz/fuzz.cmake): with clang and libFuzzer, every target gets its coverage instrumentation.
include(CheckCXXSourceCompiles)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
  check_cxx_source_compiles("#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }"
                            VIBROSWEEP_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
endif()
option(VIBROSWEEP_FUZZ "build the libFuzzer targets and their short runs in CTest (clang with libFuzzer)"
       ${VIBROSWEEP_HAVE_LIBFUZZER})
if(VIBROSWEEP_FUZZ)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fsanitize=fuzzer-no-link>)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(xsimd REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Boost REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

file(GLOB CORE_SOURCES CONFIGURE_DEPENDS src/model/*.cpp src/io/*.cpp src/sweep/*.cpp kernels/*.cpp)
add_library(vibrosweep_core STATIC ${CORE_SOURCES})
# xsimd is header-only; its Debian target drags in an xtl library that is not needed, so take the headers alone.
get_target_property(XSIMD_INCLUDE_DIRS xsimd INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(vibrosweep_core PUBLIC src ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS}
                           ${XSIMD_INCLUDE_DIRS})
target_link_libraries(vibrosweep_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                      ${HDF5_HL_LIBRARIES} ${HDF5_C_LIBRARIES})
# One translation unit per instruction set; kernels/run_lanes.cpp picks among them at run time. No FMA contraction in
# them (g++ contracts by default): their per-lane arithmetic rounds as the scalar reference does.
set_source_files_properties(kernels/arch_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-ffp-contract=off")
set_source_files_properties(kernels/arch_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma;-ffp-contract=off")
set_source_files_properties(kernels/exp_sincos_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
set_source_files_properties(kernels/exp_sincos_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma")
target_compile_definitions(vibrosweep_core PUBLIC VIBROSWEEP_VERSION="${PROJECT_VERSION}")
include(cmake/cuda.cmake)
# The Python module (docs/python.md): on when Debian's pybind11 is found; the core is then position-independent.
if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3) # Debian's python3 (numpy, h5py), not another one on PATH
endif()
find_package(pybind11 2.10 CONFIG QUIET)
option(VIBROSWEEP_PYTHON "build the Python module vibrosweep (pybind11) into build/python" ${pybind11_FOUND})
if(VIBROSWEEP_PYTHON)
  set_target_properties(vibrosweep_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(vibrosweep ${CLI_SOURCES})
target_link_libraries(vibrosweep PRIVATE vibrosweep_core CLI11::CLI11)
# MPI (Debian's OpenMPI): `mpirun -np K vibrosweep sweep ...` deals parts of a sweep to K ranks (docs/cluster.md).
find_package(MPI COMPONENTS C QUIET)
option(VIBROSWEEP_MPI "build the CLI with MPI (mpirun deals sweep parts to ranks)" ${MPI_C_FOUND})
if(VIBROSWEEP_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(vibrosweep PRIVATE MPI::MPI_C)
  target_compile_definitions(vibrosweep PRIVATE VIBROSWEEP_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()

enable_testing()
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp tests/support/*.cpp)
add_executable(vibrosweep_tests ${TEST_SOURCES})
target_include_directories(vibrosweep_tests PRIVATE tests)
target_link_libraries(vibrosweep_tests PRIVATE vibrosweep_core GTest::gtest_main Boost::headers)
target_compile_definitions(vibrosweep_tests PRIVATE VIBROSWEEP_CLI="$<TARGET_FILE:vibrosweep>" BOOST_BIND_GLOBAL_PLACEHOLDERS)
add_dependencies(vibrosweep_tests vibrosweep)
include(GoogleTest)
gtest_discover_tests(vibrosweep_tests DISCOVERY_TIMEOUT 60)
# The plotting tool's tests run the real binary through Debian's python3 (matplotlib, h5py).
if(EXISTS /usr/bin/python3)
  add_test(NAME vsplot COMMAND ${CMAKE_COMMAND} -E env VIBROSWEEP_CLI=$<TARGET_FILE:vibrosweep> MPLBACKEND=Agg
           /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_vsplot.py)
  set_tests_properties(vsplot PROPERTIES TIMEOUT ${VS_PY_TIMEOUT})
  # Runs of any size through the real program: kill and resume, slices and merge, refusals (h5py, numpy).
  add_test(NAME sweep_runs COMMAND ${CMAKE_COMMAND} -E env VIBROSWEEP_CLI=$<TARGET_FILE:vibrosweep>
           /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/python/test_sweep_runs.py)
  set_tests_properties(sweep_runs PROPERTIES TIMEOUT ${VS_PY_TIMEOUT})
  # Full disk, early signals, sizes over the limits, allocation failure, parameter ranges (tests/python/test_hardening.py).
  add_test(NAME hardening COMMAND ${CMAKE_COMMAND} -E env VIBROSWEEP_CLI=$<TARGET_FILE:vibrosweep>
           /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/python/test_hardening.py)
  set_tests_properties(hardening PROPERTIES TIMEOUT ${VS_PY_TIMEOUT})
  find_program(VS_MPIRUN mpirun)
  if(VIBROSWEEP_MPI AND VS_MPIRUN)
    # mpirun -np 2 and -np 3 against the serial run, and a killed MPI run resumed (bit-identical files).
    add_test(NAME mpi_sweep COMMAND ${CMAKE_COMMAND} -E env VIBROSWEEP_CLI=$<TARGET_FILE:vibrosweep>
             /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/python/test_mpi_sweep.py)
    set_tests_properties(mpi_sweep PROPERTIES TIMEOUT ${VS_PY_TIMEOUT} RUN_SERIAL TRUE)
  endif()
  # xarray opens the real program's files with named dimensions (tests/python/test_xarray.py): only where Debian's
  # python3 has xarray and h5netcdf (tools/install-deps installs them).
  execute_process(COMMAND /usr/bin/python3 -c "import xarray, h5netcdf" RESULT_VARIABLE VS_NO_XARRAY OUTPUT_QUIET
                  ERROR_QUIET)
  if(VS_NO_XARRAY EQUAL 0)
    add_test(NAME xarray COMMAND ${CMAKE_COMMAND} -E env VIBROSWEEP_CLI=$<TARGET_FILE:vibrosweep>
             /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/python/test_xarray.py -v)
    set_tests_properties(xarray PROPERTIES TIMEOUT ${VS_PY_TIMEOUT})
  else()
    message(STATUS "xarray test left out: /usr/bin/python3 cannot import xarray and h5netcdf")
  endif()
endif()

if(VIBROSWEEP_PYTHON)
  include(cmake/python.cmake)
endif()

# Benchmarks and study programs (tools/test --sanitize leaves them out).
option(VIBROSWEEP_BENCH "build the benchmarks and the study programs" ON)
if(VIBROSWEEP_BENCH)
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  if(BENCH_SOURCES)
    # The Odeint baseline reuses the tests' oracle integrator.
    add_executable(vibrosweep_bench ${BENCH_SOURCES} tests/support/odeint_oracle.cpp)
    target_include_directories(vibrosweep_bench PRIVATE tests)
    # The machine-peak loop once per instruction set; bench/bench_peak.cpp picks among them at run time.
    set_source_files_properties(bench/peak_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
    set_source_files_properties(bench/peak_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma")
    set_source_files_properties(bench/xsimd_exp_sincos_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
    set_source_files_properties(bench/xsimd_exp_sincos_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx2;-mfma")
    target_link_libraries(vibrosweep_bench PRIVATE vibrosweep_core benchmark::benchmark Boost::headers)
  endif()

  # "Where methods fail" studies (docs/performance.md): CSVs for tools/methods-fail; reuses the tests' odeint oracle
  # and naive mode shapes.
  add_executable(vibrosweep_failstudy bench/failstudy/methods_fail_study.cpp tests/support/odeint_oracle.cpp
                 tests/support/naive_shapes.cpp)
  target_include_directories(vibrosweep_failstudy PRIVATE tests)
  target_link_libraries(vibrosweep_failstudy PRIVATE vibrosweep_core Boost::headers)
  target_compile_definitions(vibrosweep_failstudy PRIVATE BOOST_BIND_GLOBAL_PLACEHOLDERS)

  # The speed-accuracy study behind docs/perf/speed-accuracy.png (tools/speed-accuracy runs it).
  file(GLOB TRADEOFF_SOURCES CONFIGURE_DEPENDS bench/tradeoff/*.cpp)
  add_executable(vibrosweep_tradeoff ${TRADEOFF_SOURCES} bench/paper_workload.cpp tests/support/odeint_oracle.cpp)
  target_include_directories(vibrosweep_tradeoff PRIVATE tests)
  target_link_libraries(vibrosweep_tradeoff PRIVATE vibrosweep_core CLI11::CLI11 Boost::headers)
endif()

# tests/test_tradeoff.cpp checks the study's error measure and Pareto front.
target_sources(vibrosweep_tests PRIVATE bench/tradeoff/lane_error.cpp bench/tradeoff/pareto.cpp)

include(cmake/cuda_targets.cmake)
include(tests/fuzz/fuzz.cmake)
