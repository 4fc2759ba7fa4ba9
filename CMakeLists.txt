cmake_minimum_required(VERSION 3.20)
project(cfcert VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(CFCERT_BUILD_TESTS "Build the doctest suite" ON)
option(CFCERT_BUILD_BENCH "Build the benchmarks" ON)
# Memory and undefined-behaviour checks on every target (scripts/sanitize.sh).
option(CFCERT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# libFuzzer targets for the parsers, with both sanitizers; needs clang (scripts/fuzz.sh).
option(CFCERT_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(CFCERT_SANITIZE OR CFCERT_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CFCERT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CFCERT_FUZZ needs clang (configure with CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Every dependency is a Debian package; scripts/setup-deps.sh installs them.
function(cfcert_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR
      "cfcert needs ${pkg} (Debian package: ${debian}). "
      "Run scripts/setup-deps.sh, or: apt-get install ${debian}")
  endif()
endfunction()

cfcert_require(CGAL "libcgal-dev libgmp-dev libmpfr-dev")
cfcert_require(Eigen3 "libeigen3-dev" NO_MODULE)
cfcert_require(nlohmann_json "nlohmann-json3-dev")
cfcert_require(CLI11 "libcli11-dev")
if(CFCERT_BUILD_TESTS)
  cfcert_require(doctest "doctest-dev")
endif()

# Interval code relies on the FPU rounding mode: the compiler must not
# assume round-to-nearest when it folds or reorders floating-point code,
# nor contract a*b+c into one fused operation (rounded once, not outward
# twice as the interval bounds assume).
set(CFCERT_WARNINGS -Wall -Wextra)
set(CFCERT_FP_FLAGS -frounding-math -ffp-contract=off)

# The trusted base of a certificate check (docs/certificate.md): numbers,
# models and principles (cfcert_core), and the statement layer with the
# checker (cfcert_checker), which links no search code. The engines and
# I/O (cfcert_lib) sit on top. tests/checker_standalone links the checker
# alone, so a checker that calls engine code does not build.
add_library(cfcert_core
  src/number/rational.cpp
  src/number/rational_interval.cpp
  src/number/expr.cpp
  src/model/parameters.cpp
  src/model/models.cpp
  src/model/custom.cpp
  src/model/builtin_formulas.cpp
  src/model/sumo_models.cpp
  src/principle/principles.cpp
  src/formula/formula.cpp
  src/number/transcendental.cpp
)
target_include_directories(cfcert_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(cfcert_core PUBLIC ${CFCERT_FP_FLAGS} PRIVATE ${CFCERT_WARNINGS})
target_link_libraries(cfcert_core PUBLIC CGAL::CGAL Eigen3::Eigen nlohmann_json::nlohmann_json)

add_library(cfcert_checker
  src/statement/question.cpp
  src/check/checker.cpp
  src/check/grid_checker.cpp
  src/check/mean_value.cpp
)
target_compile_options(cfcert_checker PRIVATE ${CFCERT_WARNINGS})
target_link_libraries(cfcert_checker PUBLIC cfcert_core)

add_library(cfcert_lib
  src/engine/simulate.cpp
  src/engine/replay.cpp
  src/engine/audit.cpp
  src/engine/linearize.cpp
  src/engine/certify.cpp
  src/engine/region.cpp
  src/io/region_report.cpp
  src/io/certificate.cpp
  src/io/junit.cpp
  src/io/xml.cpp
  src/io/svg_plot.cpp
  src/io/html_report.cpp
  src/engine/all_time.cpp
  src/engine/enclosure.cpp
  src/engine/centered.cpp
  src/engine/grid.cpp
  src/engine/equilibria.cpp
  src/engine/diagram.cpp
  src/io/errors.cpp
  src/io/json_exact.cpp
  src/io/spec.cpp
  src/io/atomic_file.cpp
  src/io/simulation_report.cpp
  src/io/certify_report.cpp
  src/io/readable.cpp
  src/io/sumo.cpp
)
target_include_directories(cfcert_lib PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_options(cfcert_lib PUBLIC ${CFCERT_FP_FLAGS} PRIVATE ${CFCERT_WARNINGS})
target_compile_definitions(cfcert_core PUBLIC CFCERT_VERSION="${PROJECT_VERSION}")
find_package(OpenSSL REQUIRED)
cfcert_require(pugixml "libpugixml-dev")
target_link_libraries(cfcert_lib PUBLIC cfcert_checker cfcert_core nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto pugixml)

add_executable(cfcert src/cli/main.cpp src/cli/commands.cpp src/cli/progress.cpp)
target_compile_options(cfcert PRIVATE ${CFCERT_WARNINGS})
target_link_libraries(cfcert PRIVATE cfcert_lib CLI11::CLI11)

if(CFCERT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CFCERT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CFCERT_FUZZ)
  add_subdirectory(fuzz)
endif()
