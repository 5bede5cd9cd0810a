cmake_minimum_required(VERSION 3.16)
project(rea VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(REA_WERROR "Treat warnings as errors (CI)" OFF)
option(REA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(REA_BUILD_BENCH "Build the Google Benchmark programs" ON)

option(REA_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
option(REA_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz.sh)" OFF)
# AVX2/FMA for the sensitivity GEMMs: the enhanced REA on a walking cycle in 0.58 of the time
# (docs/rea.md, speed). Whole project or nothing: Eigen's object layout depends on the vector
# width, so mixing widths across modules breaks its ABI. AUTO (the default): on where the
# machine that builds runs AVX2 and FMA code, so the programs run where they were built; OFF for
# a build to run on any x86-64 machine.
set(REA_AVX2 AUTO CACHE STRING "Compile everything with -mavx2 -mfma: AUTO (where this machine runs them), ON or OFF")
set_property(CACHE REA_AVX2 PROPERTY STRINGS AUTO ON OFF)
string(TOUPPER "${REA_AVX2}" rea_avx2)
if(rea_avx2 STREQUAL "AUTO")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-mavx2 -mfma")
  check_cxx_source_runs("
    int main() {
      __builtin_cpu_init();
      return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1;
    }" REA_MACHINE_RUNS_AVX2)
  unset(CMAKE_REQUIRED_FLAGS)
  set(rea_avx2 "${REA_MACHINE_RUNS_AVX2}")
elseif(NOT rea_avx2 MATCHES "^(ON|OFF)$")
  message(FATAL_ERROR "REA_AVX2 is '${REA_AVX2}': expected AUTO, ON or OFF")
endif()
if(rea_avx2)
  set(REA_USE_AVX2 ON CACHE INTERNAL "whether -mavx2 -mfma are on (scripts/bench-rea.sh prints it)")
else()
  set(REA_USE_AVX2 OFF CACHE INTERNAL "whether -mavx2 -mfma are on (scripts/bench-rea.sh prints it)")
endif()
message(STATUS "rea: AVX2/FMA ${REA_USE_AVX2} (REA_AVX2=${REA_AVX2})")

add_compile_options(-Wall -Wextra)
if(REA_USE_AVX2)
  add_compile_options(-mavx2 -mfma)
  # GCC 12 and later take Eigen's AVX packet loads in branches that a fixed size rules out for
  # out-of-bounds reads (GCC bug 106247, Eigen issue 2506): a false positive under -Werror.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
    add_compile_options(-Wno-array-bounds)
  endif()
endif()
if(REA_SANITIZE OR REA_FUZZ)
  # Every library and program instrumented, so the hostile-input tests run under the sanitizers.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(REA_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage feedback from the libraries too
endif()
if(REA_WERROR)
  add_compile_options(-Werror)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The library, one static library per module (src/<module>/ mirrors include/rea/<module>/), so
# a module builds and tests without the ones above it. `rea` links them all.
function(rea_module name)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(srcs)
    add_library(rea_lib_${name} STATIC ${srcs})
  else()
    add_library(rea_lib_${name} INTERFACE)
  endif()
  get_target_property(kind rea_lib_${name} TYPE)
  if(kind STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  else()
    set(scope PUBLIC)
  endif()
  target_include_directories(rea_lib_${name} ${scope} ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(rea_lib_${name} ${scope} Eigen3::Eigen ${ARGN})
endfunction()

rea_module(io tinyxml2::tinyxml2)
rea_module(cli)
# The version and commit every command reports (--version) and summary.json records.
set(REA_VERSION_SOURCE ${CMAKE_BINARY_DIR}/generated/version_info.cpp)
add_custom_target(rea_version_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${REA_VERSION_SOURCE}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${REA_VERSION_SOURCE}
  COMMENT "version and commit")
target_sources(rea_lib_cli PRIVATE ${REA_VERSION_SOURCE})
add_dependencies(rea_lib_cli rea_version_info)
rea_module(model yaml-cpp ${urdfdom_LIBRARIES} tinyxml console_bridge tinyxml2::tinyxml2)
target_include_directories(rea_lib_model PUBLIC ${urdfdom_INCLUDE_DIRS})
# saveUrdf writes through io::AtomicFile.
target_link_libraries(rea_lib_model PUBLIC rea_lib_io)
rea_module(dynamics rea_lib_model Ceres::ceres)
rea_module(config yaml-cpp)
# The preparation of a trial for the REA, in four modules (namespace rea::prep): trial data in
# (formats, lab frame, filtering, stances, checks), inverse kinematics, scaling, synthetic subjects.
rea_module(trial rea_lib_io rea_lib_config rea_lib_dynamics rea_lib_model)
rea_module(ik rea_lib_trial rea_lib_dynamics rea_lib_model Ceres::ceres)
rea_module(scale rea_lib_ik rea_lib_trial rea_lib_dynamics rea_lib_model Ceres::ceres)
rea_module(synth rea_lib_scale rea_lib_trial rea_lib_dynamics rea_lib_model)
find_package(Threads REQUIRED)
rea_module(batch rea_lib_elim rea_lib_scale rea_lib_trial rea_lib_ik rea_lib_config rea_lib_io yaml-cpp)
rea_module(elim rea_lib_cli rea_lib_scale rea_lib_ik rea_lib_trial rea_lib_io rea_lib_config rea_lib_dynamics rea_lib_model Ceres::ceres
           Threads::Threads nlohmann_json::nlohmann_json)
# CVODES (SUNDIALS 6, Debian's libsundials-dev ships the CMake package): the REA's second
# integrator, private to rollout_cvodes.cpp.
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvodes nvecserial)
target_link_libraries(rea_lib_elim PRIVATE SUNDIALS::cvodes SUNDIALS::nvecserial)

add_library(rea INTERFACE)
target_link_libraries(rea INTERFACE rea_lib_cli rea_lib_io rea_lib_model rea_lib_dynamics
                      rea_lib_config rea_lib_trial rea_lib_ik rea_lib_scale rea_lib_synth rea_lib_elim
                      rea_lib_batch)
target_compile_definitions(rea INTERFACE REA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Thin command-line programs: one per file in apps/.
file(GLOB REA_APPS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/*.cpp)
foreach(app_src ${REA_APPS})
  get_filename_component(app ${app_src} NAME_WE)
  add_executable(${app} ${app_src})
  target_link_libraries(${app} PRIVATE rea)
endforeach()

if(REA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB REA_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.cpp)
  foreach(test_src ${REA_TESTS})
    get_filename_component(test_name ${test_src} NAME_WE)
    # They count allocations by replacing malloc, which AddressSanitizer's allocator owns.
    if(REA_SANITIZE AND test_name MATCHES "_no_alloc$")
      continue()
    endif()
    add_executable(${test_name} ${test_src})
    # test_<module>_*.cpp links only its module, so modules test independently.
    string(REGEX MATCH "^test_([a-z]+)_" _m ${test_name})
    set(lib rea)
    if(_m AND TARGET rea_lib_${CMAKE_MATCH_1})
      set(lib rea_lib_${CMAKE_MATCH_1})
    endif()
    target_link_libraries(${test_name} PRIVATE ${lib} GTest::gtest GTest::gtest_main)
    target_include_directories(${test_name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
    target_compile_definitions(${test_name} PRIVATE
      REA_BINARY_DIR="${CMAKE_BINARY_DIR}" REA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "REA_SHARED_DIR=${CMAKE_SOURCE_DIR}/../shared")
  endforeach()
  # The URDF writer's test checks the written model's dynamics, one module up.
  target_link_libraries(test_model_urdf_writer PRIVATE rea_lib_dynamics)
  # The REA's synthetic-subject tests score it against a subject with known truth.
  target_link_libraries(test_elim_sensitivities PRIVATE rea_lib_synth)
  target_link_libraries(test_elim_synthetic PRIVATE rea_lib_synth)
  # The manifest's moved configs are checked with the real rea_scale, rea_ik and REA parsers.
  target_link_libraries(test_batch_manifest PRIVATE rea)
  # The provenance test reads summary.json (JSON is YAML) back.
  target_link_libraries(test_cli_rea_trials PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
endif()

if(REA_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB REA_BENCHES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/bench_*.cpp)
    foreach(bench_src ${REA_BENCHES})
      get_filename_component(bench_name ${bench_src} NAME_WE)
      add_executable(${bench_name} ${bench_src})
      target_link_libraries(${bench_name} PRIVATE rea benchmark::benchmark)
    endforeach()
  endif()
endif()

# The independent cross-check against Pinocchio (pip), through the rea_dynamics command.
if(REA_BUILD_TESTS)
  add_test(NAME crosscheck_pinocchio
           COMMAND ${CMAKE_SOURCE_DIR}/scripts/run-crosscheck.sh $<TARGET_FILE:rea_dynamics>)
  set_tests_properties(crosscheck_pinocchio PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  # The .osim export against OpenSim (pip opensim), through rea_model, rea_dynamics, rea_synth
  # and rea_calibrate (all in one build directory).
  add_test(NAME crosscheck_opensim
           COMMAND ${CMAKE_SOURCE_DIR}/scripts/run-crosscheck-opensim.sh $<TARGET_FILE_DIR:rea_model>)
  set_tests_properties(crosscheck_opensim PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  # scripts/rea-batch.sh end to end on the synthetic subject (its programs from this build).
  add_test(NAME batch_end_to_end COMMAND ${CMAKE_SOURCE_DIR}/tests/batch/test_batch.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(batch_end_to_end PROPERTIES TIMEOUT 600)
  # The same through a real single-node Slurm that the test starts and stops (77: not root).
  add_test(NAME batch_slurm COMMAND ${CMAKE_SOURCE_DIR}/tests/batch/test_batch.sh ${CMAKE_BINARY_DIR} --slurm)
  set_tests_properties(batch_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()

# The Jet instantiations: GCC's default inlining budget leaves Eigen's 8/32-wide derivative
# loops as calls inside every Jet operation; a larger budget inlines them (GCC's --param names:
# other compilers keep their defaults).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/dynamics/instantiate.cpp
    ${CMAKE_SOURCE_DIR}/src/elim/closed_loop.cpp ${CMAKE_SOURCE_DIR}/src/elim/rollout.cpp
    ${CMAKE_SOURCE_DIR}/src/elim/inertial_columns.cpp ${CMAKE_SOURCE_DIR}/src/elim/problem.cpp PROPERTIES
    COMPILE_OPTIONS "--param=max-inline-insns-single=1200;--param=max-inline-insns-auto=200;--param=inline-unit-growth=400"
    COMPILE_DEFINITIONS "EIGEN_STRONG_INLINE=__attribute__((always_inline)) inline")
endif()

# Fuzz targets, one per reader (scripts/fuzz.sh builds and runs them with generated corpora).
if(REA_FUZZ)
  file(GLOB REA_FUZZERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fuzz/fuzz_*.cpp)
  foreach(fuzz_src ${REA_FUZZERS})
    get_filename_component(fuzz_name ${fuzz_src} NAME_WE)
    add_executable(${fuzz_name} ${fuzz_src})
    target_compile_options(${fuzz_name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${fuzz_name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${fuzz_name} PRIVATE rea_lib_io rea_lib_model rea_lib_config)
    target_include_directories(${fuzz_name} PRIVATE ${CMAKE_SOURCE_DIR}/fuzz)
  endforeach()
  add_executable(make_seeds ${CMAKE_SOURCE_DIR}/fuzz/make_seeds.cpp)
  target_link_libraries(make_seeds PRIVATE rea_lib_io)
endif()

# The visual reports (scripts/rea-report.py) on a real REA run of the synthetic subject, loaded
# in headless Chromium; skipped (77) without the report dependencies, unless CI=true.
if(REA_BUILD_TESTS)
  add_test(NAME report_pages COMMAND ${CMAKE_SOURCE_DIR}/tests/report/test_reports.sh
           $<TARGET_FILE:rea_synth> $<TARGET_FILE:rea_calibrate>)
  set_tests_properties(report_pages PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
