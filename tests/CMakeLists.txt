find_package(GTest REQUIRED)
include(GoogleTest)

add_library(esr_test_fixtures STATIC cpp/fixtures.cpp)
target_link_libraries(esr_test_fixtures PUBLIC esr_core)
target_include_directories(esr_test_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)

# Unit tests: meshes built in code, seconds in all. One file per module, in the layers of native/esr.
add_executable(esr_unit_tests
  cpp/core/options_test.cpp
  cpp/core/tuning_test.cpp
  cpp/core/quality_test.cpp
  cpp/core/stats_fields_test.cpp
  cpp/core/record_test.cpp
  cpp/io/mesh_io_test.cpp
  cpp/io/stl_format_test.cpp
  cpp/io/files_test.cpp
  cpp/metrics/metrics_test.cpp
  cpp/surface/features_test.cpp
  cpp/surface/pn_triangles_test.cpp
  cpp/surface/fidelity_test.cpp
  cpp/surface/density_test.cpp
  cpp/tracking/parameterization_test.cpp
  cpp/tracking/patch_pool_test.cpp
  cpp/tracking/work_mesh_test.cpp
  cpp/pipeline/local_ops_test.cpp
  cpp/pipeline/relocation_test.cpp
  cpp/pipeline/parallel_tasks_test.cpp
  cpp/pipeline/relocation_lanes_test.cpp
  cpp/pipeline/delaunay_flips_test.cpp
  cpp/pipeline/vertex_count_test.cpp
  cpp/pipeline/area_remeshing_test.cpp
  cpp/pipeline/regularization_test.cpp
  cpp/pipeline/angle_smoothing_test.cpp
  cpp/pipeline/final_repair_test.cpp
  cpp/pipeline/memory_guard_test.cpp
  cpp/pipeline/remesh_stats_test.cpp
  cpp/pipeline/remesh_test.cpp
  cpp/pipeline/result_map_test.cpp
  cpp/pipeline/result_check_test.cpp
  cpp/pipeline/redistribution_test.cpp
  cpp/pipeline/count_tolerance_test.cpp
)
target_compile_definitions(esr_unit_tests PRIVATE ESR_MODELS_DIR="${ESR_MODELS_DIR}")
target_link_libraries(esr_unit_tests PRIVATE esr_test_fixtures GTest::gtest_main)
target_compile_options(esr_unit_tests PRIVATE -Wall -Wextra)
gtest_discover_tests(esr_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Regression tests: the models of ../shared/models (GTEST_SKIP when the folder is absent).
add_executable(esr_regression_tests cpp/regression_test.cpp)
target_link_libraries(esr_regression_tests PRIVATE esr_test_fixtures GTest::gtest_main)
target_compile_definitions(esr_regression_tests PRIVATE ESR_MODELS_DIR="${ESR_MODELS_DIR}")
target_compile_options(esr_regression_tests PRIVATE -Wall -Wextra)
gtest_discover_tests(esr_regression_tests PROPERTIES LABELS regression DISCOVERY_TIMEOUT 60)

# Fuzz targets (label fuzz): a fixed-seed run of the readers and the remesher.
if(ESR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
