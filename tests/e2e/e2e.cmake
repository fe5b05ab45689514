# End-to-end: the `headon` tool on real data against ground truth, and its handling of bad input.
set(HEADON_TOOL $<TARGET_FILE:headon>)
set(SEVEN_SCENES ${HEADON_SHARED_DIR}/data/rgbd/7scenes_redkitchen)
set(E2E_OUT ${CMAKE_CURRENT_BINARY_DIR}/e2e)
set(CHECK ${CMAKE_CURRENT_SOURCE_DIR}/e2e/run_and_check.cmake)
file(MAKE_DIRECTORY ${E2E_OUT})

# headon_e2e(name COMMAND … [EXPECT_FAIL STATUS] [EXPECT_OUTPUT REGEX] [JSON FILE CHECKS "k<=v;…"])
# EXPECT_FAIL takes the exit status the tool documents for the failure (main.cpp, commands.h): 2 for
# a bad option or argument (usage), 1 for input, output or a device it cannot use. A failure test
# also needs EXPECT_OUTPUT matching the message's reason, not only the echoed bad value.
function(headon_e2e name)
  cmake_parse_arguments(E "" "JSON;EXPECT_OUTPUT;EXPECT_FAIL" "COMMAND;CHECKS" ${ARGN})
  # Lists inside one -D argument keep their semicolons escaped so add_test passes them whole.
  string(REPLACE ";" "\\;" command "${E_COMMAND}")
  string(REPLACE ";" "\\;" checks "${E_CHECKS}")
  set(defs "-DCOMMAND=${command}")
  if("EXPECT_FAIL" IN_LIST E_KEYWORDS_MISSING_VALUES OR (DEFINED E_EXPECT_FAIL AND NOT E_EXPECT_FAIL MATCHES "^[12]$"))
    message(FATAL_ERROR "e2e.${name}: EXPECT_FAIL needs the exit status: 2 (bad option or argument) or 1 (input it "
                        "cannot use)")
  endif()
  if(DEFINED E_EXPECT_FAIL)
    if(NOT DEFINED E_EXPECT_OUTPUT)
      message(FATAL_ERROR "e2e.${name}: a failure test needs EXPECT_OUTPUT, a pattern of the message saying why")
    endif()
    list(APPEND defs -DEXPECT_EXIT=${E_EXPECT_FAIL})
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

# Every kernel against its CPU reference, as a user runs it: all of the 115 checks ran (a stage
# whose checks silently stop running must fail too; docs/accuracy.md states the count) and passed.
headon_e2e(conformance
  COMMAND ${HEADON_TOOL} conformance --face-model ${E2E_OUT}/face_model.glb --json ${E2E_OUT}/conformance.json
  JSON ${E2E_OUT}/conformance.json CHECKS "checks[]==115;failed<=0;validation_messages<=0")
set_tests_properties(e2e.conformance PROPERTIES FIXTURES_REQUIRED face_model)

# 7-Scenes redkitchen frames 0–99. Thresholds: the figures measured on lavapipe (docs/accuracy.md),
# ATE and unaligned drift each, plus 20 %. Lavapipe reproduces them to every digit from run to run;
# the margin is for another driver's float summation order and for tuning within what the
# parameters' 2× sensitivity moves (≤ 0.35 cm, icp_params.h), while a change that costs a fifth of
# the accuracy fails. Measured (cm, ATE / unaligned): point-to-plane 2.063 / 8.116, hybrid
# 0.840 / 1.308, keyframe point-to-plane 1.058 / 3.091. (Open3D 0.20 on the same frames, the
# issue's original bar: 11.3 / 2.0 cm unaligned.)
headon_e2e(odometry_point_to_plane
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --first 0 --last 99 --method point-to-plane
          --json ${E2E_OUT}/odometry_p2p.json --trajectory ${E2E_OUT}/odometry_p2p.txt
  JSON ${E2E_OUT}/odometry_p2p.json CHECKS "frames>=100;ate_rmse_m<=0.0248;unaligned_rmse_m<=0.0974")
headon_e2e(odometry_hybrid
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --first 0 --last 99 --method hybrid
          --json ${E2E_OUT}/odometry_hybrid.json
  JSON ${E2E_OUT}/odometry_hybrid.json CHECKS "frames>=100;ate_rmse_m<=0.0101;unaligned_rmse_m<=0.0157")
headon_e2e(odometry_keyframe
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --first 0 --last 99 --mode keyframe
          --json ${E2E_OUT}/odometry_keyframe.json
  JSON ${E2E_OUT}/odometry_keyframe.json CHECKS "frames>=100;ate_rmse_m<=0.0127;unaligned_rmse_m<=0.0371")

include(${CMAKE_CURRENT_LIST_DIR}/tsdf.cmake)

# Bad input: a clear message naming the file or folder and why, and exit status 1 (2 for a bad option).
add_test(NAME e2e.make_broken_sequences
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${SEVEN_SCENES}/frames -DOUT=${E2E_OUT}/broken
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/make_broken_sequences.cmake)
set_tests_properties(e2e.make_broken_sequences PROPERTIES FIXTURES_SETUP broken_sequences)
headon_e2e(odometry_wrong_path EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} odometry --sequence ${E2E_OUT}/no_such_sequence
  EXPECT_OUTPUT "no_such_sequence': no such directory")
headon_e2e(odometry_missing_frame EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} odometry --sequence ${E2E_OUT}/broken/missing_frame
  EXPECT_OUTPUT "frame 2 is missing: [^ ]*/frame-000002.depth.png")
headon_e2e(odometry_corrupt_png EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} odometry --sequence ${E2E_OUT}/broken/corrupt_png
  EXPECT_OUTPUT "depth PNG '[^']*/frame-000001.depth.png': corrupt, truncated or unsupported image")
headon_e2e(odometry_bad_method EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --method sideways
  EXPECT_OUTPUT "unknown --method 'sideways' [(]point-to-plane or hybrid[)]")
set_tests_properties(e2e.odometry_missing_frame e2e.odometry_corrupt_png PROPERTIES FIXTURES_REQUIRED broken_sequences)

include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/convert.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/capture.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/synth.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/options.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/landmarks.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/facefit.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/transfer.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/body.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/segmentation.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/eyes.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/calibrate.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/params.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/render.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/gaze.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/torso.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/track.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/reenact.cmake)
