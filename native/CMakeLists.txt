# esr_core: the whole method, static and free of Python, so every stage is testable from C++.
# One folder a layer; each layer uses only the layers listed above it.
add_library(esr_core STATIC
  # core: the mesh type, options, errors, progress, records
  esr/core/options.cpp
  esr/core/tuning.cpp
  esr/core/quality.cpp
  esr/core/record.cpp
  # io: reading, validating and writing meshes
  esr/io/mesh_io.cpp
  esr/io/mesh_formats.cpp
  esr/io/stl_format.cpp
  esr/io/files.cpp
  # metrics: Table 1's quality, distances
  esr/metrics/triangle_tree.cpp
  esr/metrics/metrics.cpp
  esr/metrics/stats_report.cpp
  # surface: the original mesh as a surface (features, PN triangles, fidelity, density)
  esr/surface/features.cpp
  esr/surface/pn_triangles.cpp
  esr/surface/fidelity.cpp
  esr/surface/density.cpp
  # tracking: the work mesh and its map onto the original (patches, parameterization)
  esr/tracking/parameterization.cpp
  esr/tracking/patch_pool.cpp
  esr/tracking/work_mesh.cpp
  esr/tracking/surface_map.cpp
  # pipeline: local operations, relocation and its slabs, the four stages, the final repair and
  # the driver
  esr/pipeline/local_ops.cpp
  esr/pipeline/relocation.cpp
  esr/pipeline/parallel_tasks.cpp
  esr/pipeline/relocation_lanes.cpp
  esr/pipeline/delaunay_flips.cpp
  esr/pipeline/vertex_count.cpp
  esr/pipeline/area_remeshing.cpp
  esr/pipeline/redistribution.cpp
  esr/pipeline/count_tolerance.cpp
  esr/pipeline/regularization.cpp
  esr/pipeline/angle_smoothing.cpp
  esr/pipeline/final_repair.cpp
  esr/pipeline/memory_guard.cpp
  esr/pipeline/result_check.cpp
  esr/pipeline/remesh_stats.cpp
  esr/pipeline/result_map.cpp
  esr/pipeline/remesh.cpp
)
target_include_directories(esr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(esr_core PUBLIC OpenMeshCore Eigen3::Eigen Threads::Threads)
# OpenMesh asserts would abort Blender: the core is always built with NDEBUG
# (our own checks are ESR_CHECK, which throws and stays on in release).
target_compile_definitions(esr_core PUBLIC NDEBUG _USE_MATH_DEFINES)
target_compile_options(esr_core PRIVATE -Wall -Wextra)

add_executable(esr-remesh cli/esr_remesh.cpp cli/terminal_progress.cpp)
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
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python"
    # Ready to ship as it is (build_addon.py bundles it): the shared libraries it needs are
    # looked for beside it first. libstdc++ stays the system's (docs/DESIGN.md, "One zip for
    # every Blender").
    BUILD_RPATH "$ORIGIN"
    INSTALL_RPATH "$ORIGIN")

  # esr-batch (docs/DESIGN.md, "Batches"): the package copied beside the module, and a
  # launcher in bin/ that runs it with the interpreter the module is built for. configure_file
  # makes CMake copy a file again whenever it changes.
  foreach(file __init__.py __main__.py cli.py inputs.py mesh_size.py job.py manifest.py
               local_pool.py dask_pool.py progress.py)
    configure_file(python/esr_batch/${file} ${CMAKE_BINARY_DIR}/python/esr_batch/${file} COPYONLY)
  endforeach()
  configure_file(python/esr-batch.in ${CMAKE_BINARY_DIR}/launcher/esr-batch @ONLY)
  file(COPY ${CMAKE_BINARY_DIR}/launcher/esr-batch DESTINATION ${CMAKE_BINARY_DIR}/bin
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
endif()

# Measurement tools (they only report; speed goals are not tests).
add_executable(esr-tracking-bench ${PROJECT_SOURCE_DIR}/bench/tracking_bench.cpp)
target_link_libraries(esr-tracking-bench PRIVATE esr_core)
