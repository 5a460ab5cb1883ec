cmake_minimum_required(VERSION 3.25)
project(rheo-campaign VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra)

find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(LAMMPS REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GSL REQUIRED)
find_package(GTest REQUIRED)

# Internal headers of the installed LAMMPS version (scripts/setup fetches them). They carry
# LAMMPS's own fmt v7, so only the rheo_lammps target sees them; everything else uses the
# system fmt.
set(LAMMPS_SOURCE_HEADERS "${CMAKE_SOURCE_DIR}/third_party/lammps-src/src" CACHE PATH
    "src/ folder of the LAMMPS source matching liblammps")
if(NOT EXISTS "${LAMMPS_SOURCE_HEADERS}/neigh_request.h")
  message(FATAL_ERROR "LAMMPS internal headers missing in ${LAMMPS_SOURCE_HEADERS}: run scripts/setup")
endif()

execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE RHEO_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT RHEO_GIT_REVISION)
  set(RHEO_GIT_REVISION "unknown")
endif()
configure_file(src/build_info.h.in ${CMAKE_BINARY_DIR}/generated/build_info.h @ONLY)

# Everything that does not touch LAMMPS internals: common types, spec, render, run
# orchestration, store, analysis.
file(GLOB_RECURSE RHEO_CORE_SOURCES CONFIGURE_DEPENDS
     src/common/*.cpp src/spec/*.cpp src/render/*.cpp src/run/*.cpp src/store/*.cpp src/analysis/*.cpp
     src/scale/*.cpp)
# The worker's stages drive LAMMPS: they go into rheo-campaign-lammps only.
list(REMOVE_ITEM RHEO_CORE_SOURCES ${CMAKE_SOURCE_DIR}/src/run/point_stages.cpp)
add_library(rheo_core STATIC ${RHEO_CORE_SOURCES})
target_include_directories(rheo_core PUBLIC src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rheo_core PUBLIC fmt::fmt nlohmann_json::nlohmann_json SQLite::SQLite3
                      GSL::gsl)

# Our LAMMPS styles and the LAMMPS session, compiled against LAMMPS's internal headers.
file(GLOB RHEO_LAMMPS_SOURCES CONFIGURE_DEPENDS src/lammps/*.cpp)
add_library(rheo_lammps STATIC ${RHEO_LAMMPS_SOURCES})
target_include_directories(rheo_lammps BEFORE PRIVATE ${LAMMPS_SOURCE_HEADERS})
target_include_directories(rheo_lammps PUBLIC src)
target_compile_definitions(rheo_lammps PRIVATE LAMMPS_SMALLBIG)
target_link_libraries(rheo_lammps PUBLIC LAMMPS::lammps MPI::MPI_CXX)
# The pair style: no FMA contraction by the compiler in the reference loops
# (pair_lubricate_bmpoly.cpp), their vector variants (pair_lubricate_bmpoly_simd.cpp) and
# the test that compares them bit for bit: the fused multiply-adds are written out
# (simd_lanes.h), so every path rounds at the same places. The vector loops also get
# -O3 and no errno or trap semantics for their sqrt and divisions (same results: no
# -ffast-math, no -march; their functions carry their own AVX2 or AVX-512 target
# attributes, and the variant is chosen at run time).
set_source_files_properties(src/lammps/pair_lubricate_bmpoly.cpp PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off")
set_source_files_properties(src/lammps/pair_lubricate_bmpoly_simd.cpp PROPERTIES
    COMPILE_OPTIONS "-O3;-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
set_source_files_properties(tests/test_lubrication_resistance.cpp PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off")

# Two executables: rheo-campaign (every command; no LAMMPS or MPI, so that the
# orchestrator, merge and status start in milliseconds) and rheo-campaign-lammps next to
# it (`worker`, `lmp`: the commands that run LAMMPS; rheo-campaign execs it for them).
file(GLOB RHEO_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
list(REMOVE_ITEM RHEO_CLI_SOURCES ${CMAKE_SOURCE_DIR}/src/cli/worker_command.cpp)
add_executable(rheo-campaign src/main.cpp ${RHEO_CLI_SOURCES})
target_link_libraries(rheo-campaign PRIVATE rheo_core CLI11::CLI11)
target_compile_definitions(rheo-campaign PRIVATE
    RHEO_DEFAULT_TEMPLATE_DIR="${CMAKE_SOURCE_DIR}/templates")
add_executable(rheo-campaign-lammps src/lammps_main.cpp src/cli/worker_command.cpp
               src/run/point_stages.cpp)
target_link_libraries(rheo-campaign-lammps PRIVATE rheo_core rheo_lammps)
add_dependencies(rheo-campaign rheo-campaign-lammps)

enable_testing()
include(GoogleTest)
# One test executable per file: tests/test_*.cpp use rheo_core only, tests/lammps/test_*.cpp
# also drive real LAMMPS instances with our styles.
file(GLOB RHEO_CORE_TESTS CONFIGURE_DEPENDS tests/test_*.cpp)
foreach(test_source ${RHEO_CORE_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_link_libraries(${test_name} PRIVATE rheo_core GTest::gtest_main)
  target_compile_definitions(${test_name} PRIVATE
      RHEO_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data"
      RHEO_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      RHEO_BINARY="$<TARGET_FILE:rheo-campaign>")
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()
file(GLOB RHEO_LAMMPS_TESTS CONFIGURE_DEPENDS tests/lammps/test_*.cpp)
foreach(test_source ${RHEO_LAMMPS_TESTS})
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  target_include_directories(${test_name} BEFORE PRIVATE ${LAMMPS_SOURCE_HEADERS})
  target_compile_definitions(${test_name} PRIVATE LAMMPS_SMALLBIG
      RHEO_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/tests/data")
  target_link_libraries(${test_name} PRIVATE rheo_lammps GTest::gtest)
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()
# Scripted end-to-end tests (CLI exit codes, demo campaign, kill -9 resume).
file(GLOB RHEO_SCRIPT_TESTS CONFIGURE_DEPENDS tests/cli/test_*.sh)
foreach(test_script ${RHEO_SCRIPT_TESTS})
  get_filename_component(test_name ${test_script} NAME_WE)
  add_test(NAME cli.${test_name} COMMAND bash ${test_script} $<TARGET_FILE:rheo-campaign>
           ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.${test_name} PROPERTIES TIMEOUT 1200)
  # The Slurm tests share one single-node Slurm, which each starts and stops.
  if(test_name MATCHES "slurm")
    set_tests_properties(cli.${test_name} PROPERTIES RESOURCE_LOCK slurm)
  endif()
endforeach()
