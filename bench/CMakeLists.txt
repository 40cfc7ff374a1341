# Benchmark peer: CGAL isotropic remeshing as a command-line tool.
# A standalone project, deliberately not part of the top-level build (CGAL is not a dependency
# of the add-on). Build it beside the main build:
#   cmake -S bench -B build-bench -G Ninja && cmake --build build-bench -j 2
cmake_minimum_required(VERSION 3.16)
project(esr_bench LANGUAGES CXX)

# Release unless told otherwise: timings of a debug CGAL (with its assertions) mean nothing.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 rather than CMake's -O3 default for Release, and no -march=native: a plain, portable
# build of CGAL, as a user of the Debian package would get it. Forced so that re-configuring an
# existing build dir cannot silently keep other flags.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags" FORCE)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Debian's CGAL 5.5 is header-only; this pulls in Boost and GMP/MPFR through CGAL::CGAL.
find_package(CGAL REQUIRED)

add_executable(esr-cgal-remesh cgal_isotropic.cpp)
target_link_libraries(esr-cgal-remesh PRIVATE CGAL::CGAL)
target_compile_options(esr-cgal-remesh PRIVATE -Wall -Wextra)
