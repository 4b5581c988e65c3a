cmake_minimum_required(VERSION 3.25)
project(vibrochute VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VIBROCHUTE_WERROR "Treat warnings as errors" ON)
option(VIBROCHUTE_TESTS "Build the test suite" ON)
# The release preset turns this on: the engine is built where it runs. With FMA contraction off,
# wider vectors change no result (IEEE +, -, *, /, sqrt are exact-rounded lane by lane).
option(VIBROCHUTE_NATIVE "Compile for this machine's instruction set (-march=native)" OFF)
# Loops that read grains through pair indices stay scalar (engine/core/scalar_loops.hpp): measured
# faster on AMD Zen 4; OFF lets the vectoriser use gathers (try it with make bench on other cores).
option(VIBROCHUTE_SCALAR_INDEXED "Keep the pair-indexed loops scalar" ON)

# No FMA contraction: the same source gives the same trajectory bit for bit whatever -march is,
# and the physics stays comparable with LAMMPS built without it. No errno from sqrt: the results are
# the same, and the force loop needs no branch to a library call.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno)
if(VIBROCHUTE_NATIVE)
  # GCC 12 reports maybe-uninitialized inside its own AVX-512 headers (a known false positive).
  add_compile_options(-march=native -Wno-maybe-uninitialized)
endif()
# The option and the macro are one name (engine/core/scalar_loops.hpp reads it as 0 or 1).
if(VIBROCHUTE_SCALAR_INDEXED)
  add_compile_definitions(VIBROCHUTE_SCALAR_INDEXED=1)
else()
  add_compile_definitions(VIBROCHUTE_SCALAR_INDEXED=0)
endif()
if(VIBROCHUTE_WERROR)
  add_compile_options(-Werror)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Threads REQUIRED)

# Version and git hash are regenerated at every build, so provenance never goes stale.
set(VERSION_CPP ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(vibrochute_version ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${VERSION_CPP}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${VERSION_CPP}
  COMMENT "Stamping version and git hash")

file(GLOB_RECURSE ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/*.cpp)
list(FILTER ENGINE_SOURCES EXCLUDE REGEX ".*/engine/cli/.*")
list(FILTER ENGINE_SOURCES EXCLUDE REGEX ".*/engine/bench/.*")
# The Slurm task script is a file of its own (shellcheck reads it: tests), embedded verbatim.
set(SLURM_TASK_CPP ${CMAKE_BINARY_DIR}/generated/slurm_task.cpp)
add_custom_command(OUTPUT ${SLURM_TASK_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_SOURCE_DIR}/engine/campaign/slurm_task.sh -DOUT=${SLURM_TASK_CPP}
          -DNAME=kSlurmTaskBody -P ${CMAKE_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/engine/campaign/slurm_task.sh ${CMAKE_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding engine/campaign/slurm_task.sh")
add_library(vibrochute_engine STATIC ${ENGINE_SOURCES} ${VERSION_CPP} ${SLURM_TASK_CPP})
add_dependencies(vibrochute_engine vibrochute_version)
target_include_directories(vibrochute_engine PUBLIC ${CMAKE_SOURCE_DIR}/engine)
target_include_directories(vibrochute_engine SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(vibrochute_engine PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus ${HDF5_C_LIBRARIES} Threads::Threads)

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/cli/*.cpp)
add_executable(vibrochute ${CLI_SOURCES})
target_link_libraries(vibrochute PRIVATE vibrochute_engine CLI11::CLI11)

if(VIBROCHUTE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Benchmarks (`make bench`): Google Benchmark cases of the engine, and the LAMMPS comparison.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/bench/*.cpp)
  add_executable(vibrochute_bench ${BENCH_SOURCES})
  target_link_libraries(vibrochute_bench PRIVATE vibrochute_engine benchmark::benchmark)
  target_compile_definitions(vibrochute_bench PRIVATE VIBROCHUTE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(VIBROCHUTE_TESTS)
    # The cases that drive the force loop outside a simulation's step run to the end (one whose own
    # workspace held the springs when the simulation read its list aborted `make bench`); their
    # flowing states are cached in the working directory (~30 s the first time).
    set(BENCH_SMOKE_DIR ${CMAKE_BINARY_DIR}/tests/bench_smoke)
    file(MAKE_DIRECTORY ${BENCH_SMOKE_DIR})
    add_test(NAME bench.force_cases_run
             COMMAND vibrochute_bench --benchmark_filter=BM_\(SelectContacts|Forces\) --benchmark_min_time=0.01
             WORKING_DIRECTORY ${BENCH_SMOKE_DIR})
    set_tests_properties(bench.force_cases_run PROPERTIES LABELS cli)
  endif()
endif()
file(GLOB PEER_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/engine/bench/peer/*.cpp)
add_executable(vibrochute_peer_bench ${PEER_BENCH_SOURCES})
target_link_libraries(vibrochute_peer_bench PRIVATE vibrochute_engine CLI11::CLI11)
# GCC 12 reports maybe-uninitialized inside <regex> under -O2 + sanitizers (a false positive).
target_compile_options(vibrochute_peer_bench PRIVATE -Wno-maybe-uninitialized)
target_compile_definitions(vibrochute_peer_bench PRIVATE VIBROCHUTE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
