# esr_core: the whole method, static and free of Python, so every stage is testable from C++.
add_library(esr_core STATIC
  esr/options.cpp
  esr/mesh_io.cpp
  esr/mesh_formats.cpp
  esr/triangle_tree.cpp
  esr/metrics.cpp
  esr/record.cpp
  esr/stats_report.cpp
  esr/features.cpp
  esr/pn_triangles.cpp
  esr/fidelity.cpp
  esr/parameterization.cpp
  esr/patch_pool.cpp
  esr/work_mesh.cpp
  esr/surface_map.cpp
  esr/relocation.cpp
  esr/density.cpp
  esr/local_ops.cpp
  esr/area_remeshing.cpp
  esr/vertex_count.cpp
  esr/regularization.cpp
  esr/remesh.cpp
)
target_include_directories(esr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(esr_core PUBLIC OpenMeshCore Eigen3::Eigen Threads::Threads)
# OpenMesh asserts would abort Blender: the core is always built with NDEBUG
# (our own checks are ESR_CHECK, which throws and stays on in release).
target_compile_definitions(esr_core PUBLIC NDEBUG _USE_MATH_DEFINES)
target_compile_options(esr_core PRIVATE -Wall -Wextra)

add_executable(esr-remesh cli/esr_remesh.cpp)
target_link_libraries(esr-remesh PRIVATE esr_core)
target_compile_definitions(esr-remesh PRIVATE ESR_VERSION="${PROJECT_VERSION}")
target_compile_options(esr-remesh PRIVATE -Wall -Wextra)

if(ESR_BUILD_PYTHON)
  # Build against the interpreter Blender runs (scripts/build.sh passes Python_EXECUTABLE).
  find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  pybind11_add_module(esr_native python/bindings.cpp)
  target_link_libraries(esr_native PRIVATE esr_core)
  target_compile_definitions(esr_native PRIVATE ESR_VERSION="${PROJECT_VERSION}")
  set_target_properties(esr_native PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python")
endif()

# Measurement tools (they only report; speed goals are not tests).
add_executable(esr-tracking-bench ${PROJECT_SOURCE_DIR}/bench/tracking_bench.cpp)
target_link_libraries(esr-tracking-bench PRIVATE esr_core)
