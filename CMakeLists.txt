cmake_minimum_required(VERSION 3.22)
# C is enabled because CMake's FindHDF5 needs it.
project(dicamp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DICAMP_WITH_MPI "Build MPI scale-out of dicamp run (when OpenMPI is found)" ON)
option(DICAMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DICAMP_NAN_INIT "Debug aid: initialise Eigen matrices with NaN" OFF)
option(DICAMP_BUILD_TESTS "Build the test suite" ON)
option(DICAMP_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(DICAMP_TEST_TIERS "unit;validation;system" CACHE STRING "Test tiers to build (tests/<tier>)")

add_compile_options(-Wall -Wextra -Wpedantic)
if(DICAMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # The instrumentation makes GCC 12 report false -Wmaybe-uninitialized inside <regex> and
  # std::function (documented for -fsanitize); the Release build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)
if(DICAMP_WITH_MPI)
  find_package(MPI COMPONENTS C)
endif()

# Git commit recorded with every result (STYLE.md 11).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE DICAMP_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DICAMP_GIT_COMMIT)
  set(DICAMP_GIT_COMMIT "unknown")
endif()

# ---- dicamp_core: physics, Eigen only, no file I/O -------------------------------------------
file(GLOB DICAMP_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/*.cpp)
add_library(dicamp_core STATIC ${DICAMP_CORE_SOURCES})
add_library(dicamp::core ALIAS dicamp_core)
target_include_directories(dicamp_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(dicamp_core PUBLIC Eigen3::Eigen)
if(DICAMP_NAN_INIT)
  target_compile_definitions(dicamp_core PUBLIC EIGEN_INITIALIZE_MATRICES_BY_NAN)
endif()

# ---- dicamp_postproc: fatigue and envelope algorithms, no file I/O, no core ------------------
file(GLOB DICAMP_POSTPROC_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/postproc/*.cpp)
add_library(dicamp_postproc STATIC ${DICAMP_POSTPROC_SOURCES})
add_library(dicamp::postproc ALIAS dicamp_postproc)
target_include_directories(dicamp_postproc PUBLIC ${CMAKE_SOURCE_DIR})

# ---- dicamp_campaign: all I/O (configs, SQLite, HDF5, CSV, report) -------------------------
# campaign/{config,io,plan,run,post}: the subfolders are the architecture (README "Layout").
file(GLOB_RECURSE DICAMP_CAMPAIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/campaign/*.cpp)
list(FILTER DICAMP_CAMPAIGN_SOURCES EXCLUDE REGEX ".*/campaign/cli/.*")
# configs/sn_curves.toml (the S-N curve library, campaign/post/sn_library.cpp) is compiled in,
# so that the binary needs no data folder; editing it re-runs the configure step.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/configs/sn_curves.toml)
file(READ ${CMAKE_SOURCE_DIR}/configs/sn_curves.toml DICAMP_SN_CURVES_TOML)
configure_file(${CMAKE_SOURCE_DIR}/campaign/post/sn_library_text.cpp.in
               ${CMAKE_BINARY_DIR}/generated/sn_library_text.cpp @ONLY)
list(APPEND DICAMP_CAMPAIGN_SOURCES ${CMAKE_BINARY_DIR}/generated/sn_library_text.cpp)
add_library(dicamp_campaign STATIC ${DICAMP_CAMPAIGN_SOURCES})
add_library(dicamp::campaign ALIAS dicamp_campaign)
target_include_directories(dicamp_campaign PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(dicamp_campaign PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(dicamp_campaign
  PUBLIC dicamp_core dicamp_postproc
  PRIVATE TBB::tbb SQLite::SQLite3 ${HDF5_C_LIBRARIES} tomlplusplus::tomlplusplus
          Threads::Threads)
target_compile_definitions(dicamp_campaign PRIVATE
  DICAMP_VERSION="${PROJECT_VERSION}" DICAMP_GIT_COMMIT="${DICAMP_GIT_COMMIT}"
  DICAMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(DICAMP_WITH_MPI AND MPI_C_FOUND)
  target_link_libraries(dicamp_campaign PRIVATE MPI::MPI_C)
  target_compile_definitions(dicamp_campaign PUBLIC DICAMP_HAVE_MPI=1)
endif()

# ---- dicamp_cli: the thin command line (Boost.Program_options) over dicamp_campaign ---------
# Its own target so that tests and benchmarks link only the library they test.
file(GLOB DICAMP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/campaign/cli/*.cpp)
list(FILTER DICAMP_CLI_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(dicamp_cli STATIC ${DICAMP_CLI_SOURCES})
target_link_libraries(dicamp_cli PUBLIC dicamp_campaign PRIVATE Boost::program_options)
target_include_directories(dicamp_cli PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(dicamp_cli PRIVATE
  DICAMP_VERSION="${PROJECT_VERSION}" DICAMP_GIT_COMMIT="${DICAMP_GIT_COMMIT}"
  DICAMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(dicamp ${CMAKE_SOURCE_DIR}/campaign/cli/main.cpp)
target_link_libraries(dicamp PRIVATE dicamp_cli)

# ---- tests ----------------------------------------------------------------------------------
if(DICAMP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One executable per test file: tests/<tier>/test_<name>.cpp -> <tier>_<name>, labelled <tier>
  # (and long for test_<name>_long.cpp).
  function(dicamp_add_test tier file)
    get_filename_component(stem ${file} NAME_WE)
    string(REGEX REPLACE "^test_" "" name ${stem})
    set(target ${tier}_${name})
    add_executable(${target} ${file})
    target_link_libraries(${target} PRIVATE dicamp_campaign GTest::gtest GTest::gtest_main)
    # Only the tests that call the command line's functions link it (the fuzz replay does).
    file(READ ${file} test_source)
    string(REGEX MATCH "campaign/cli/|fuzz_support\\.hpp" uses_cli "${test_source}")
    if(uses_cli)
      target_link_libraries(${target} PRIVATE dicamp_cli)
    endif()
    target_compile_definitions(${target} PRIVATE
      DICAMP_EXE="$<TARGET_FILE:dicamp>" DICAMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      DICAMP_TEST_TMP="${CMAKE_BINARY_DIR}/test_tmp")
    if(tier STREQUAL "system")
      add_dependencies(${target} dicamp)
    endif()
    if(stem MATCHES "_long$")
      # Long tier (scripts/test runs it only with --long): one CTest test per file, labelled
      # <tier> and long (a list label does not survive gtest_discover_tests' PROPERTIES).
      add_test(NAME ${tier}.${name} COMMAND ${target})
      set_tests_properties(${tier}.${name} PROPERTIES LABELS "${tier};long"
                           SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
    else()
      gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST
        PROPERTIES LABELS ${tier} TEST_PREFIX "${tier}.")
    endif()
  endfunction()
  foreach(tier ${DICAMP_TEST_TIERS})
    file(GLOB tier_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${tier}/test_*.cpp)
    foreach(f ${tier_files})
      dicamp_add_test(${tier} ${f})
    endforeach()
  endforeach()
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test_tmp)
  # The layout rule (no file over 500 lines, no function over 80, without a written reason):
  # scripts/check_sizes lists each breach as file:line.
  add_test(NAME unit.layout_sizes COMMAND ${CMAKE_SOURCE_DIR}/scripts/check_sizes ${CMAKE_SOURCE_DIR})
  set_tests_properties(unit.layout_sizes PROPERTIES LABELS unit)
  # The cluster tier: a one-machine Slurm running the scripts/ examples (tests/cluster,
  # ~25 s). Release builds only; skipped (exit 77) where Slurm is missing or cannot start.
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    add_test(NAME cluster.slurm COMMAND ${CMAKE_SOURCE_DIR}/tests/cluster/test_cluster.sh $<TARGET_FILE:dicamp>)
    set_tests_properties(cluster.slurm PROPERTIES LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 900)
  endif()
endif()

# The benchmarks are built by `scripts/bench` (target `benchmarks`), not by the default build:
# eleven programs of Google Benchmark templates, ~2 min of a 2-core build that scripts/test
# (25 min budget) does not need.
if(DICAMP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/bench/bench_*.cpp)
  add_custom_target(benchmarks)
  foreach(f ${bench_files})
    get_filename_component(stem ${f} NAME_WE)
    add_executable(${stem} EXCLUDE_FROM_ALL ${f})
    add_dependencies(benchmarks ${stem})
    target_link_libraries(${stem} PRIVATE dicamp_campaign benchmark::benchmark)
    target_compile_definitions(${stem} PRIVATE DICAMP_SOURCE_DIR="${CMAKE_SOURCE_DIR}" DICAMP_EXE="$<TARGET_FILE:dicamp>")
  endforeach()
endif()

# libFuzzer targets (tests/fuzz, preset `fuzz`, clang only; README "Fuzzing").
option(DICAMP_FUZZ "Build the libFuzzer targets in tests/fuzz (clang)" OFF)
if(DICAMP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
