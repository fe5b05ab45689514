# End-to-end: the `headon` tool on real data against ground truth, and its handling of bad input.
set(HEADON_TOOL $<TARGET_FILE:headon>)
set(SEVEN_SCENES ${HEADON_SHARED_DIR}/data/rgbd/7scenes_redkitchen)
set(E2E_OUT ${CMAKE_CURRENT_BINARY_DIR}/e2e)
set(CHECK ${CMAKE_CURRENT_SOURCE_DIR}/e2e/run_and_check.cmake)
file(MAKE_DIRECTORY ${E2E_OUT})

function(headon_e2e name)
  cmake_parse_arguments(E "EXPECT_FAIL" "JSON;EXPECT_OUTPUT" "COMMAND;CHECKS" ${ARGN})
  # Lists inside one -D argument keep their semicolons escaped so add_test passes them whole.
  string(REPLACE ";" "\\;" command "${E_COMMAND}")
  string(REPLACE ";" "\\;" checks "${E_CHECKS}")
  set(defs "-DCOMMAND=${command}")
  if(E_EXPECT_FAIL)
    list(APPEND defs -DEXPECT_FAIL=ON)
  endif()
  if(E_EXPECT_OUTPUT)
    list(APPEND defs "-DEXPECT_OUTPUT=${E_EXPECT_OUTPUT}")
  endif()
  if(E_JSON)
    list(APPEND defs -DJSON=${E_JSON} "-DCHECKS=${checks}")
  endif()
  add_test(NAME e2e.${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${CHECK})
  set_tests_properties(e2e.${name} PROPERTIES ENVIRONMENT "HEADON_VALIDATION=1")
endfunction()

# The ICT face model converted by our own tool (into the build tree: ../shared is read-only in CI).
headon_e2e(model_convert
  COMMAND ${HEADON_TOOL} model convert --ict ${HEADON_SHARED_DIR}/assets/ict-facekit.tar.xz
          --out ${E2E_OUT}/face_model.glb --json ${E2E_OUT}/face_model.json
  JSON ${E2E_OUT}/face_model.json CHECKS "max_error_m<=0.00005;file_bytes>=1000000")
set_tests_properties(e2e.model_convert PROPERTIES FIXTURES_SETUP face_model)

# Every kernel against its CPU reference, as a user runs it.
headon_e2e(conformance
  COMMAND ${HEADON_TOOL} conformance --face-model ${E2E_OUT}/face_model.glb --json ${E2E_OUT}/conformance.json
  JSON ${E2E_OUT}/conformance.json CHECKS "failed<=0")
set_tests_properties(e2e.conformance PROPERTIES FIXTURES_REQUIRED face_model)

# 7-Scenes redkitchen frames 0–99, frame to frame. Thresholds: Open3D 0.20's multi-scale
# odometry on the same frames (docs/performance.md): PointToPlane 11.3 cm, Hybrid 2.0 cm.
headon_e2e(odometry_point_to_plane
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --first 0 --last 99 --method point-to-plane
          --json ${E2E_OUT}/odometry_p2p.json --trajectory ${E2E_OUT}/odometry_p2p.txt
  JSON ${E2E_OUT}/odometry_p2p.json CHECKS "frames>=100;ate_rmse_m<=0.113;unaligned_rmse_m<=0.113")
headon_e2e(odometry_hybrid
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --first 0 --last 99 --method hybrid
          --json ${E2E_OUT}/odometry_hybrid.json
  JSON ${E2E_OUT}/odometry_hybrid.json CHECKS "frames>=100;ate_rmse_m<=0.020;unaligned_rmse_m<=0.020")
headon_e2e(odometry_keyframe
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --first 0 --last 99 --mode keyframe
          --json ${E2E_OUT}/odometry_keyframe.json
  JSON ${E2E_OUT}/odometry_keyframe.json CHECKS "frames>=100;ate_rmse_m<=0.020")

include(${CMAKE_CURRENT_LIST_DIR}/tsdf.cmake)

# Bad input: a clear message naming the file or folder, and a non-zero exit.
add_test(NAME e2e.make_broken_sequences
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${SEVEN_SCENES}/frames -DOUT=${E2E_OUT}/broken
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/make_broken_sequences.cmake)
set_tests_properties(e2e.make_broken_sequences PROPERTIES FIXTURES_SETUP broken_sequences)
headon_e2e(odometry_wrong_path EXPECT_FAIL
  COMMAND ${HEADON_TOOL} odometry --sequence ${E2E_OUT}/no_such_sequence
  EXPECT_OUTPUT "no_such_sequence")
headon_e2e(odometry_missing_frame EXPECT_FAIL
  COMMAND ${HEADON_TOOL} odometry --sequence ${E2E_OUT}/broken/missing_frame
  EXPECT_OUTPUT "frame-000002.depth.png")
headon_e2e(odometry_corrupt_png EXPECT_FAIL
  COMMAND ${HEADON_TOOL} odometry --sequence ${E2E_OUT}/broken/corrupt_png
  EXPECT_OUTPUT "frame-000001.depth.png")
headon_e2e(odometry_bad_method EXPECT_FAIL
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --method sideways
  EXPECT_OUTPUT "unknown --method 'sideways'")
set_tests_properties(e2e.odometry_missing_frame e2e.odometry_corrupt_png PROPERTIES FIXTURES_REQUIRED broken_sequences)

include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/convert.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/capture.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/synth.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/landmarks.cmake)
