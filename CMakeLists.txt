cmake_minimum_required(VERSION 3.18)
project(ExplicitRemesh VERSION 0.1.0 LANGUAGES CXX)

option(ESR_BUILD_TESTS "Build the GoogleTest unit and regression tests" ON)
option(ESR_BUILD_PYTHON "Build the pybind11 module esr_native" ON)
option(ESR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (in a build folder of its own: scripts/sanitize.sh)" OFF)
option(ESR_BUILD_FUZZERS "Build the fuzz targets of tests/fuzz (libFuzzer with clang)" OFF)
set(ESR_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/models" CACHE PATH
    "Folder with the test meshes (cow.off, ...); regression tests skip when it is absent")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Executables (the CLI, the tests) land in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

# Sanitizers: every target, so that the library, the tests and the fuzz targets are checked
# alike. The Python module is left out: it would need the sanitizer runtime preloaded into
# Python.
if(ESR_SANITIZE)
  set(ESR_BUILD_PYTHON OFF)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer sees the coverage of everything it runs, the library included.
if(ESR_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(OpenMesh REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(native)

if(ESR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
