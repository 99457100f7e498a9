find_package(GTest REQUIRED)
# One executable: CGAL headers make every translation unit slow to compile.
add_executable(daqm_tests test_jacobian_metric.cpp test_combiners.cpp test_pose_input.cpp test_end_to_end.cpp
  test_cross_field.cpp test_quad_mesh.cpp)
target_link_libraries(daqm_tests PRIVATE Deformation_aware_quad_meshing GTest::gtest_main)
# The shared pose sets live beside the checkout; tests skip cleanly without them.
target_compile_definitions(daqm_tests PRIVATE DAQM_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
include(GoogleTest)
gtest_discover_tests(daqm_tests DISCOVERY_TIMEOUT 60)

# The command-line program, as a user runs it.
if(TARGET daqm)
  set(arm ${CMAKE_CURRENT_BINARY_DIR}/arm_poses)
  add_test(NAME cli.example_poses COMMAND daqm example-poses --out ${arm} --poses 4)
  set_tests_properties(cli.example_poses PROPERTIES FIXTURES_SETUP arm PASS_REGULAR_EXPRESSION "wrote 4 poses")
  add_test(NAME cli.metric COMMAND daqm metric ${arm} --metric shape --combine exact-max
           --out ${CMAKE_CURRENT_BINARY_DIR}/arm_fields.ply --report ${CMAKE_CURRENT_BINARY_DIR}/arm_report.json)
  set_tests_properties(cli.metric PROPERTIES FIXTURES_REQUIRED arm PASS_REGULAR_EXPRESSION "unit quads.*ratio 1\\.[1-9]")
  add_test(NAME cli.missing_file_fails COMMAND daqm metric ${CMAKE_CURRENT_BINARY_DIR}/no_such_pose.obj)
  set_tests_properties(cli.missing_file_fails PROPERTIES WILL_FAIL TRUE)
  add_test(NAME cli.missing_file_message COMMAND daqm metric ${CMAKE_CURRENT_BINARY_DIR}/no_such_pose.obj)
  set_tests_properties(cli.missing_file_message PROPERTIES PASS_REGULAR_EXPRESSION "error: reference pose 0 .*no_such_pose.obj.*file not found")
  add_test(NAME cli.bad_option_fails COMMAND daqm metric ${arm} --combine nonsense)
  set_tests_properties(cli.bad_option_fails PROPERTIES WILL_FAIL TRUE FIXTURES_REQUIRED arm)
endif()
