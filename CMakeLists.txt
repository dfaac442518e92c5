cmake_minimum_required(VERSION 3.20)
project(gaitcast VERSION 0.1.0 LANGUAGES C CXX)

# Predicts future joint trajectories and gait events from joint velocities
# (Tanghe et al., "Gait Trajectory and Event Prediction from State Estimation for
# Exoskeletons during Gait"). See README.md and docs/.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(GAITCAST_SANITIZE "none" CACHE STRING "Sanitizer build: none, address (ASan+UBSan) or thread (TSan)")
set_property(CACHE GAITCAST_SANITIZE PROPERTY STRINGS none address thread)
option(GAITCAST_BUILD_DDS "Build the Fast DDS services" ON)
# Tests only when gaitcast is the top-level project (not when a consumer add_subdirectory()s it).
option(GAITCAST_BUILD_TESTS "Build tests and benchmarks" ${PROJECT_IS_TOP_LEVEL})
# libFuzzer targets of tests/fuzz (deploy/fuzz). Clang only; everything is then compiled with
# ASan+UBSan and libFuzzer's coverage instrumentation. Build them with --target gaitcast_fuzzers.
option(GAITCAST_FUZZ "Build the libFuzzer targets (clang; implies ASan+UBSan)" OFF)

add_compile_options(-Wall -Wextra)
# UBSan stops at the first report, except pointer-overflow, which instead goes through the
# runtime suppressions (tests/sanitizers/ubsan.supp, UBSAN_OPTIONS halt_on_error=1 still stops
# on anything not suppressed): Eigen 3.4's Block of an empty matrix offsets its null data
# pointer inside Eigen's headers (the mean-only model, m = 0, has zero-column matrices).
set(GAITCAST_UBSAN_FLAGS -fno-sanitize-recover=undefined -fsanitize-recover=pointer-overflow)
if(GAITCAST_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer ${GAITCAST_UBSAN_FLAGS})
  add_link_options(-fsanitize=address,undefined)
elseif(GAITCAST_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT GAITCAST_SANITIZE STREQUAL "none")
  message(FATAL_ERROR "GAITCAST_SANITIZE must be none, address or thread (got '${GAITCAST_SANITIZE}')")
endif()
if(GAITCAST_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GAITCAST_FUZZ needs clang: configure with CC=clang CXX=clang++ (got ${CMAKE_CXX_COMPILER_ID})")
  endif()
  if(NOT GAITCAST_SANITIZE STREQUAL "none")
    message(FATAL_ERROR "GAITCAST_FUZZ already builds with ASan+UBSan: leave GAITCAST_SANITIZE at none")
  endif()
  # -gline-tables-only after RelWithDebInfo's -g (clang keeps the last): sanitizer reports
  # still name file:line of every frame, and each file compiles 10-15 % faster (estimator.cpp:
  # 15.6 s -> 13.1 s here; the ASan build is the longest stage of CI).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      ${GAITCAST_UBSAN_FLAGS} -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

# True in every build compiled with ASan (GAITCAST_SANITIZE=address, and the fuzz build, whose
# test suite deploy/test-sanitizers ci runs): tests set their ASAN_OPTIONS from it.
if(GAITCAST_SANITIZE STREQUAL "address" OR GAITCAST_FUZZ)
  set(GAITCAST_ASAN ON)
else()
  set(GAITCAST_ASAN OFF)
endif()

# Executables land next to each other in build/bin so scripts find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)

# Where the read-only shared data lives (tests skip when absent).
set(GAITCAST_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Folder holding paper/, data/ and docs/")

if(GAITCAST_BUILD_DDS)
  # Found here, not in idl/, because imported targets are directory-scoped and common/dds,
  # common/runtime and services link fastrtps too. Targets have no namespace in Fast DDS 2.9.
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  # Before common/: common/dds links gaitcast_idl and uses its generated headers.
  add_subdirectory(idl)
endif()
add_subdirectory(common)
add_subdirectory(services)
if(GAITCAST_BUILD_DDS)
  # The client library for controllers (C++, C, Python), installed with its CMake package.
  add_subdirectory(client)
endif()
include(cmake/install.cmake)
include(cmake/package.cmake)

if(GAITCAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
