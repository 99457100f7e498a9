# Timed drivers printing tables; run by hand, never by ctest (timings are noisy).
add_executable(bench_metric_throughput metric_throughput.cpp)
target_link_libraries(bench_metric_throughput PRIVATE Deformation_aware_quad_meshing)
target_compile_definitions(bench_metric_throughput PRIVATE DAQM_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
add_executable(bench_remesh remesh.cpp)
target_link_libraries(bench_remesh PRIVATE Deformation_aware_quad_meshing)
target_compile_definitions(bench_remesh PRIVATE DAQM_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
