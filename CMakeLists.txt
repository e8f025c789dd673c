cmake_minimum_required(VERSION 3.25)
project(a3syn VERSION 0.1.0 LANGUAGES CXX)

option(A3SYN_WERROR "Treat compiler warnings as errors" OFF)
option(A3SYN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(A3SYN_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(A3SYN_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer (CI's second build)" OFF)
option(A3SYN_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh)" OFF)
# compile_commands.json for scripts/tidy.sh.
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(assimp REQUIRED)
find_package(PNG REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
# stb (libstb-dev) is header-only for us: image_decode.cpp compiles stb_image itself, so only
# the include directory is taken from stb.pc, not its -lstb.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB stb)
if(NOT STB_FOUND)
  message(FATAL_ERROR "stb not found through pkg-config (stb.pc): install libstb-dev")
endif()

# Warnings are a target property so every a3syn target opts in explicitly.
add_library(a3syn_warnings INTERFACE)
# -Wrestrict and -Wmaybe-uninitialized are off: GCC 12 reports false positives for them in
# libstdc++ string code and Eigen at -O3 (GCC bugs 105329, 105651). Clang has neither option
# (and -Werror makes an unknown one an error), so they are GCC's only.
target_compile_options(a3syn_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict -Wno-maybe-uninitialized>
  $<$<BOOL:${A3SYN_WERROR}>:-Werror>)
target_compile_features(a3syn_warnings INTERFACE cxx_std_20)
# Every a3syn target links a3syn_warnings, so the sanitizers ride on it too: our code is
# instrumented, system libraries are not. UB is fatal (no recovery) so a finding fails the test
# that hit it; frame pointers and line tables make the reports readable.
if(A3SYN_SANITIZE OR A3SYN_FUZZ)
  set(a3syn_sanitizers address,undefined)
  target_compile_options(a3syn_warnings INTERFACE -fsanitize=${a3syn_sanitizers}
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g1
    # -O1 (after the build type's -O3, so it wins): ASan's usual level, a much cheaper compile.
    -O1)
  target_link_options(a3syn_warnings INTERFACE -fsanitize=${a3syn_sanitizers})
endif()
if(A3SYN_FUZZ)
  # Coverage for libFuzzer in every a3syn library; the fuzz targets link the fuzzer itself.
  target_compile_options(a3syn_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

add_subdirectory(src/a3syn)
add_subdirectory(apps/a3syn)

if(A3SYN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(A3SYN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(A3SYN_FUZZ)
  add_subdirectory(fuzz)
endif()
