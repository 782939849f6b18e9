# settler: particle-resolved simulations of settling disks, swept and classified as a service.
# Layers (each depends only on those below): cli -> web -> orchestrator -> engine -> schema.
cmake_minimum_required(VERSION 3.25)
project(settler VERSION 0.1.0 LANGUAGES C CXX)  # C too: FindHDF5 needs it

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Off (the default): a baseline x86-64 binary that runs on any x86-64 CPU, the lattice kernels
# compiled for several SIMD targets and the best one picked at run time (Highway's dynamic
# dispatch). On: everything tuned for the build machine's CPU only (-march=native).
option(SETTLER_NATIVE "Tune for this CPU only (-march=native, 512-bit vectors, one SIMD target)" OFF)
option(SETTLER_WERROR "Treat warnings as errors" OFF)
option(SETTLER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SETTLER_FUZZ "Sanitizer build with the libFuzzer harnesses (clang; see scripts/fuzz.sh)" OFF)
set(SETTLER_PREFETCH_LINES 4 CACHE STRING "Software prefetch distance of the sweep, cache lines (0: off)")

add_compile_options(-Wall -Wextra -ffp-contract=fast)
if(SETTLER_WERROR)
  add_compile_options(-Werror)
endif()
if(SETTLER_FUZZ)
  # Every library instrumented for libFuzzer's coverage, AddressSanitizer and UBSan (which
  # aborts on its first finding, so a finding is a crash libFuzzer reports).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fsanitize=fuzzer-no-link -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SETTLER_NATIVE)
  # Zen tuning prefers 256-bit vectors by default; the lattice kernel wants full zmm rows.
  add_compile_options(-march=native -mprefer-vector-width=512)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Google Highway: portable explicit SIMD (aligned/streaming stores, masks). Debian ships no CMake
# package for 1.0.3, so find the header and library. The kernels (lattice/stream_collide.cpp,
# perf/bandwidth.cpp) go through hwy/foreach_target.h: in the default build they are compiled
# for AVX3 (AVX-512), AVX2, SSE4 and the scalar fallback (SSSE3 left out: no CPU worth
# dispatching to lacks SSE4) and the best the CPU runs is chosen at run time; a native build
# compiles only its static target (so does the fuzzing build, which scripts/fuzz.sh makes
# native: it fuzzes readers and the server, not the kernels).
find_path(HWY_INCLUDE_DIR hwy/highway.h REQUIRED)
find_library(HWY_LIBRARY hwy REQUIRED)
add_library(hwy_static INTERFACE)
target_include_directories(hwy_static INTERFACE ${HWY_INCLUDE_DIR})
target_link_libraries(hwy_static INTERFACE ${HWY_LIBRARY})
if(SETTLER_NATIVE)
  target_compile_definitions(hwy_static INTERFACE HWY_COMPILE_ONLY_STATIC=1)
else()
  target_compile_definitions(hwy_static INTERFACE HWY_DISABLED_TARGETS=HWY_SSSE3)
endif()

add_subdirectory(engine)
add_subdirectory(orchestrator)
add_subdirectory(web)
if(SETTLER_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  add_subdirectory(validation)
  add_subdirectory(cli)
endif()

if(SETTLER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
