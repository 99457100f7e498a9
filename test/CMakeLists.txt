find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # gltf_io.h
# One executable: CGAL headers make every translation unit slow to compile.
add_executable(daqm_tests test_jacobian_metric.cpp test_combiners.cpp test_pose_input.cpp test_end_to_end.cpp
  test_cross_field.cpp test_quad_mesh.cpp test_integer_parametrization.cpp test_quad_cleanup.cpp test_evaluation.cpp
  test_face_graphs.cpp)
target_link_libraries(daqm_tests PRIVATE Deformation_aware_quad_meshing GTest::gtest_main nlohmann_json::nlohmann_json)
# Every test includes test_meshes.h (the package, CGAL, Eigen, GoogleTest):
# parsed once, not in each translation unit.
target_precompile_headers(daqm_tests PRIVATE test_meshes.h)
# Two unity translation units, one per core of CI's machine, each with three
# of the files that run the whole pipeline: its templates are instantiated
# and optimized twice instead of six times (doc/ci.md has the times).
set_target_properties(daqm_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
# g++ takes the included files for headers and warns of their test fixtures in anonymous namespaces.
target_compile_options(daqm_tests PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
set_source_files_properties(test_quad_mesh.cpp test_end_to_end.cpp test_evaluation.cpp test_jacobian_metric.cpp
  test_combiners.cpp PROPERTIES UNITY_GROUP pipeline_a)
set_source_files_properties(test_face_graphs.cpp test_integer_parametrization.cpp test_quad_cleanup.cpp
  test_pose_input.cpp test_cross_field.cpp PROPERTIES UNITY_GROUP pipeline_b)
# OpenMesh, where installed, as one more FaceGraph the pipeline runs on.
find_package(OpenMesh CONFIG QUIET)
if(TARGET OpenMeshCore)
  target_link_libraries(daqm_tests PRIVATE OpenMeshCore)
  target_compile_definitions(daqm_tests PRIVATE DAQM_HAVE_OPENMESH)  # for test_face_graphs.cpp
endif()
# The shared pose sets live beside the checkout; tests skip cleanly without them.
target_compile_definitions(daqm_tests PRIVATE DAQM_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
                                             DAQM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(GoogleTest)
# Cases that remesh whole shared pose sets (or many meshes) take minutes each
# under AddressSanitizer and UndefinedBehaviorSanitizer, 10 to 20 times their
# optimized time: they carry the label `slow`, so that .ci/sanitize runs the
# rest of the suite (`ctest -LE slow`) within CI's time. Every case is
# discovered once, by one of the two calls.
set(DAQM_SLOW_TESTS "Data/*:CrossField.SalientGuidance*:QuadMesh.SharedPoseSets*:QuadMesh.AMouthShut*:\
QuadMesh.FaceCountSearch*:QuadMesh.SambasHand*:IntegerParametrization.SharedSets*:QuadCleanup.*OnSharedSets:\
PoseRepair.DirtySharedSet*:NamedParameters.Chains*:Evaluation.ExtremalMetric*:Evaluation.CreasesKeep*:FaceGraphs.*PipelinesQuadMesh*")
gtest_discover_tests(daqm_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${DAQM_SLOW_TESTS}")
gtest_discover_tests(daqm_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${DAQM_SLOW_TESTS}" PROPERTIES LABELS slow)

# The command-line program, as a user runs it.
if(TARGET daqm)
  set(arm ${CMAKE_CURRENT_BINARY_DIR}/arm_poses)
  add_test(NAME cli.example_poses COMMAND daqm example-poses --out ${arm} --poses 4)
  set_tests_properties(cli.example_poses PROPERTIES FIXTURES_SETUP arm PASS_REGULAR_EXPRESSION "wrote 4 poses")
  add_test(NAME cli.metric COMMAND daqm metric ${arm} --metric shape --combine exact-max
           --out ${CMAKE_CURRENT_BINARY_DIR}/arm_fields.ply --report ${CMAKE_CURRENT_BINARY_DIR}/arm_report.json)
  set_tests_properties(cli.metric PROPERTIES FIXTURES_REQUIRED arm PASS_REGULAR_EXPRESSION "unit quads.*ratio 1\\.[1-9]")
  add_test(NAME cli.metric_guidance_poses COMMAND daqm metric ${arm} --guidance-poses 2 --quiet)
  set_tests_properties(cli.metric_guidance_poses PROPERTIES FIXTURES_REQUIRED arm PASS_REGULAR_EXPRESSION "guided poses +2\n")
  # A log is not a terminal: each stage's end on a line of its own, never "1.0sposition field".
  add_test(NAME cli.progress_in_a_log COMMAND daqm remesh ${arm} --faces 1500 --metric shape --combine exact-max
           --out ${CMAKE_CURRENT_BINARY_DIR}/progress_quads.obj)
  set_tests_properties(cli.progress_in_a_log PROPERTIES FIXTURES_REQUIRED arm
                       PASS_REGULAR_EXPRESSION "position field and extraction +100.0% +[0-9.]+s\n"
                       FAIL_REGULAR_EXPRESSION "[0-9]s[a-zA-Z]")
  add_test(NAME cli.missing_file_fails COMMAND daqm metric ${CMAKE_CURRENT_BINARY_DIR}/no_such_pose.obj)
  set_tests_properties(cli.missing_file_fails PROPERTIES WILL_FAIL TRUE)
  add_test(NAME cli.missing_file_message COMMAND daqm metric ${CMAKE_CURRENT_BINARY_DIR}/no_such_pose.obj)
  set_tests_properties(cli.missing_file_message PROPERTIES PASS_REGULAR_EXPRESSION "error: reference pose 0 .*no_such_pose.obj.*file not found")
  add_test(NAME cli.bad_option_fails COMMAND daqm metric ${arm} --combine nonsense)
  set_tests_properties(cli.bad_option_fails PROPERTIES WILL_FAIL TRUE FIXTURES_REQUIRED arm)
  # Output paths are checked before any computation (no summary printed).
  set(nowhere ${CMAKE_CURRENT_BINARY_DIR}/no_such_folder)
  add_test(NAME cli.unwritable_out_fails COMMAND daqm remesh ${arm} --out ${nowhere}/quads.obj)
  set_tests_properties(cli.unwritable_out_fails PROPERTIES WILL_FAIL TRUE FIXTURES_REQUIRED arm)
  add_test(NAME cli.unwritable_out_message COMMAND daqm remesh ${arm} --out ${nowhere}/quads.obj --report ${CMAKE_CURRENT_BINARY_DIR}/unwritten.json)
  set_tests_properties(cli.unwritable_out_message PROPERTIES FIXTURES_REQUIRED arm
                       PASS_REGULAR_EXPRESSION "--out: cannot write .*no_such_folder/quads.obj: folder .*no_such_folder does not exist"
                       FAIL_REGULAR_EXPRESSION "input poses")
  add_test(NAME cli.unwritten_report_absent COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/unwritten.json)
  set_tests_properties(cli.unwritten_report_absent PROPERTIES WILL_FAIL TRUE DEPENDS cli.unwritable_out_message)
  add_test(NAME cli.unknown_mesh_format_message COMMAND daqm remesh ${arm} --out ${CMAKE_CURRENT_BINARY_DIR}/quads.stl)
  set_tests_properties(cli.unknown_mesh_format_message PROPERTIES FIXTURES_REQUIRED arm
                       PASS_REGULAR_EXPRESSION "quads.stl: the file name must end in .obj, .ply or .off"
                       FAIL_REGULAR_EXPRESSION "input poses")
  add_test(NAME cli.folder_under_a_file_message COMMAND daqm remesh ${arm} --poses-out ${arm}/0000.obj/poses)
  set_tests_properties(cli.folder_under_a_file_message PROPERTIES FIXTURES_REQUIRED arm
                       PASS_REGULAR_EXPRESSION "--poses-out: cannot write folder .*0000.obj/poses: .*0000.obj is not a folder"
                       FAIL_REGULAR_EXPRESSION "input poses")
endif()
if(TARGET daqm)
  add_test(NAME cli.remesh COMMAND daqm remesh ${arm} --faces 800 --out ${CMAKE_CURRENT_BINARY_DIR}/arm_quads.obj
           --poses-out ${CMAKE_CURRENT_BINARY_DIR}/arm_quad_poses --report ${CMAKE_CURRENT_BINARY_DIR}/arm_remesh.json)
  set_tests_properties(cli.remesh PROPERTIES FIXTURES_REQUIRED arm FIXTURES_SETUP arm_quads
                       PASS_REGULAR_EXPRESSION "boundary edges / euler +0 / 2")
  add_test(NAME cli.remesh_wrote_every_pose COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/arm_quad_poses/0003.obj)
  set_tests_properties(cli.remesh_wrote_every_pose PROPERTIES FIXTURES_REQUIRED arm_quads PASS_REGULAR_EXPRESSION "f +[0-9]+ [0-9]+ [0-9]+ [0-9]+")
  add_test(NAME cli.remesh_report_keys COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/arm_remesh.json)
  set_tests_properties(cli.remesh_report_keys PROPERTIES FIXTURES_REQUIRED arm_quads
                       PASS_REGULAR_EXPRESSION "\"euler_characteristic\": 2.*\"timings_s\".*\"extraction\"")
  # Every combiner the library has, with its own argument (the blend weight).
  add_test(NAME cli.remesh_blend COMMAND daqm remesh ${arm} --faces 300 --combine blend --blend 0.25 --quiet
           --report ${CMAKE_CURRENT_BINARY_DIR}/arm_blend.json)
  set_tests_properties(cli.remesh_blend PROPERTIES FIXTURES_REQUIRED arm FIXTURES_SETUP arm_blend
                       PASS_REGULAR_EXPRESSION "euclidean / blend / curvature.*boundary edges / euler +0 / 2")
  add_test(NAME cli.remesh_blend_report COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/arm_blend.json)
  set_tests_properties(cli.remesh_blend_report PROPERTIES FIXTURES_REQUIRED arm_blend
                       PASS_REGULAR_EXPRESSION "\"blend\": 0.25,.*\"combine\": \"blend\"")
  # glTF out (morph targets, animation) and back in as a pose set.
  set(glb ${CMAKE_CURRENT_BINARY_DIR}/arm_quads.glb)
  add_test(NAME cli.remesh_gltf COMMAND daqm remesh ${arm} --faces 300 --quiet --gltf ${glb})
  set_tests_properties(cli.remesh_gltf PROPERTIES FIXTURES_REQUIRED arm FIXTURES_SETUP arm_glb
                       PASS_REGULAR_EXPRESSION "glTF with morph targets +.*arm_quads.glb")
  add_test(NAME cli.gltf_as_poses COMMAND daqm metric ${glb} --repair --quiet)
  set_tests_properties(cli.gltf_as_poses PROPERTIES FIXTURES_REQUIRED arm_glb
                       PASS_REGULAR_EXPRESSION "repair of the input +nothing to repair.*poses / vertices / faces +4 / [0-9]+ / [0-9]+")
  add_test(NAME cli.gltf_needs_glb COMMAND daqm remesh ${arm} --gltf ${CMAKE_CURRENT_BINARY_DIR}/arm.gltf)
  set_tests_properties(cli.gltf_needs_glb PROPERTIES FIXTURES_REQUIRED arm
                       PASS_REGULAR_EXPRESSION "arm.gltf: the file name must end in .glb" FAIL_REGULAR_EXPRESSION "input poses")
  # Where Debian's Blender is installed, its importer reads one shape key per pose.
  find_program(BLENDER blender)
  if(BLENDER)
    add_test(NAME cli.gltf_blender_shape_keys COMMAND ${BLENDER} --background --factory-startup --python-expr
             "import bpy,sys; bpy.ops.import_scene.gltf(filepath='${glb}'); o=[x for x in bpy.data.objects if x.type=='MESH'][0]; k=o.data.shape_keys; print('shape keys', len(k.key_blocks) if k else 0); sys.stdout.flush()")
    set_tests_properties(cli.gltf_blender_shape_keys PROPERTIES FIXTURES_REQUIRED arm_glb PASS_REGULAR_EXPRESSION "shape keys 4")
  else()
    message(STATUS "blender not found: the glTF import check in Blender is not run")
  endif()
  add_test(NAME cli.fields_min COMMAND daqm fields ${arm} --faces 300 --combine min --quiet)
  set_tests_properties(cli.fields_min PROPERTIES FIXTURES_REQUIRED arm PASS_REGULAR_EXPRESSION "index sum 8/4")
  add_test(NAME cli.fields COMMAND daqm fields ${arm} --faces 800 --guidance none --out ${CMAKE_CURRENT_BINARY_DIR}/arm_xfields.ply
           --report ${CMAKE_CURRENT_BINARY_DIR}/arm_xfields.json)
  set_tests_properties(cli.fields PROPERTIES FIXTURES_REQUIRED arm PASS_REGULAR_EXPRESSION "index sum 8/4")
endif()
if(TARGET daqm)
  set(eval ${CMAKE_CURRENT_BINARY_DIR}/arm_eval)
  add_test(NAME cli.evaluate COMMAND daqm evaluate --quad ${CMAKE_CURRENT_BINARY_DIR}/arm_quads.obj ${arm}
           --report ${eval}.json --csv ${eval}.csv --colors ${eval}_colors)
  set_tests_properties(cli.evaluate PROPERTIES FIXTURES_REQUIRED arm_quads FIXTURES_SETUP arm_eval
                       PASS_REGULAR_EXPRESSION "worst +[0-9.]+e-0[2-9]")
  add_test(NAME cli.evaluate_report_keys COMMAND ${CMAKE_COMMAND} -E cat ${eval}.json)
  set_tests_properties(cli.evaluate_report_keys PROPERTIES FIXTURES_REQUIRED arm_eval PASS_REGULAR_EXPRESSION
                       "\"poses\".*\"corner_angle_deviation_mean_deg\".*\"file\".*\"hausdorff_relative\".*\"index\".*\"scaled_jacobian_min\".*\"quad\".*\"irregular_vertices\".*\"worst\".*\"hausdorff_relative\"")
  add_test(NAME cli.evaluate_csv_has_every_pose COMMAND ${CMAKE_COMMAND} -E cat ${eval}.csv)
  set_tests_properties(cli.evaluate_csv_has_every_pose PROPERTIES FIXTURES_REQUIRED arm_eval PASS_REGULAR_EXPRESSION "\n3,[^\n]*0003.obj,")
  add_test(NAME cli.evaluate_colors COMMAND ${CMAKE_COMMAND} -E cat ${eval}_colors/0003.ply)
  set_tests_properties(cli.evaluate_colors PROPERTIES FIXTURES_REQUIRED arm_eval PASS_REGULAR_EXPRESSION "property double distance")
  # A mesh of another pose does not lie on pose 0: refused with the vertex named.
  add_test(NAME cli.evaluate_off_reference COMMAND daqm evaluate --quad ${CMAKE_CURRENT_BINARY_DIR}/arm_quad_poses/0003.obj ${arm})
  set_tests_properties(cli.evaluate_off_reference PROPERTIES FIXTURES_REQUIRED arm_quads
                       PASS_REGULAR_EXPRESSION "error: the quad mesh does not lie on reference pose 0: its vertex [0-9]+ is")
  # A preview: the first and the last of the arm's 4 poses.
  add_test(NAME cli.evaluate_some_poses COMMAND daqm evaluate --quad ${CMAKE_CURRENT_BINARY_DIR}/arm_quads.obj ${arm}
           --evaluate-poses 2 --csv ${eval}_two.csv --quiet)
  set_tests_properties(cli.evaluate_some_poses PROPERTIES FIXTURES_REQUIRED arm_quads FIXTURES_SETUP arm_eval_two
                       PASS_REGULAR_EXPRESSION "worst ")
  add_test(NAME cli.evaluate_some_poses_csv COMMAND ${CMAKE_COMMAND} -E cat ${eval}_two.csv)
  set_tests_properties(cli.evaluate_some_poses_csv PROPERTIES FIXTURES_REQUIRED arm_eval_two
                       PASS_REGULAR_EXPRESSION "\n0,[^\n]*0000.obj,.*\n1,[^\n]*0003.obj," FAIL_REGULAR_EXPRESSION "0001.obj|0002.obj|\n2,")
  add_test(NAME cli.remesh_evaluate COMMAND daqm remesh ${arm} --faces 400 --evaluate --report ${CMAKE_CURRENT_BINARY_DIR}/arm_remesh_eval.json)
  set_tests_properties(cli.remesh_evaluate PROPERTIES FIXTURES_REQUIRED arm PASS_REGULAR_EXPRESSION "worst ")
endif()

# find_package as a downstream project uses it: install into a scratch
# prefix, build test/consumer against it, run it. It compiles the pipeline
# once more, so it starts first (COST) beside the other tests.
add_test(NAME consumer.find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(consumer.find_package PROPERTIES TIMEOUT 1500 COST 1000 LABELS slow)

# The examples run as documentation does: each checks its own result and fails with it.
foreach(example extremal_metric_example power_mean_combiner scalar_hessian_metric jacobian_field)
  if(TARGET ${example})
    add_test(NAME example.${example} COMMAND ${example})
  endif()
endforeach()
if(TARGET evaluate_streamed AND TARGET daqm)
  add_test(NAME example.evaluate_streamed COMMAND evaluate_streamed ${CMAKE_CURRENT_BINARY_DIR}/arm_quads.obj ${arm})
  set_tests_properties(example.evaluate_streamed PROPERTIES FIXTURES_REQUIRED arm_quads
                       PASS_REGULAR_EXPRESSION "0003.obj: Hausdorff.*streamed and in memory agree")
endif()
if(TARGET remesh_animation)
  add_test(NAME example.remesh_animation COMMAND remesh_animation ${CMAKE_CURRENT_BINARY_DIR}/arm-animation-quads 800)
  set_tests_properties(example.remesh_animation PROPERTIES PASS_REGULAR_EXPRESSION "0003.obj: [0-9]+ quads.*worst pose: Hausdorff")
endif()
if(TARGET fields_for_paraview)
  add_test(NAME example.fields_for_paraview COMMAND fields_for_paraview ${CMAKE_CURRENT_BINARY_DIR}/arm-fields.ply)
endif()
if(TARGET cross_field_render)
  add_test(NAME example.cross_field_render COMMAND cross_field_render ${CMAKE_CURRENT_BINARY_DIR}/arm-cross.ply)
endif()
