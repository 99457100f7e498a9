find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(daqm daqm.cpp command_metric.cpp command_remesh.cpp command_fields.cpp command_evaluate.cpp)
target_link_libraries(daqm PRIVATE Deformation_aware_quad_meshing CLI11::CLI11 nlohmann_json::nlohmann_json)
# The package, CGAL and CLI11 parsed once for the five files; the two that
# run the pipeline in one unity translation unit, the rest in another.
target_precompile_headers(daqm PRIVATE commands.h <nlohmann/json.hpp>)
set_target_properties(daqm PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
set_source_files_properties(command_remesh.cpp command_fields.cpp PROPERTIES UNITY_GROUP pipeline)
set_source_files_properties(daqm.cpp command_metric.cpp command_evaluate.cpp PROPERTIES UNITY_GROUP other)
install(TARGETS daqm)
