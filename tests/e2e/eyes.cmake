# `headon eyes` (compute/eyes, docs/accuracy.md "Eye calibration"): a short synthetic eye
# calibration against the proxy fused from the same actor's short body calibration, and bad input.
# Included from e2e.cmake.
set(EYES_OUT ${E2E_OUT}/eyes)
file(MAKE_DIRECTORY ${EYES_OUT})

# Actor 3. The eye protocol's 20 s sampled at 3 frames per second (60 frames: 4 per target, the
# first of each in the saccade) keeps the real timing of fixations and blinks at a tenth of the
# frames; the body swivel in 20 frames (~9° steps) and one frame of the empty scene.
add_test(NAME e2e.eyes_setup_eyes
         COMMAND ${HEADON_TOOL} synth --actor 3 --scenario eye-calibration --frames 60 --fps 3 --out ${EYES_OUT}/eyes
                 --overwrite --face-model ${E2E_OUT}/face_model.glb)
add_test(NAME e2e.eyes_setup_body
         COMMAND ${HEADON_TOOL} synth --actor 3 --scenario body-calibration --frames 20 --out ${EYES_OUT}/body
                 --overwrite --face-model ${E2E_OUT}/face_model.glb)
add_test(NAME e2e.eyes_setup_background
         COMMAND ${HEADON_TOOL} synth --actor 3 --scenario background --frames 1 --out ${EYES_OUT}/background
                 --overwrite --face-model ${E2E_OUT}/face_model.glb)
# Another camera (the Kinect preset: fx 525 instead of 570.3) and another person: actor 5's
# frontal body frame alone (5 frames span the swivel; frame 2 faces the camera), fused into a
# front-only proxy, which is all the first eye frame sees.
add_test(NAME e2e.eyes_setup_kinect
         COMMAND ${HEADON_TOOL} synth --actor 3 --scenario eye-calibration --frames 3 --sensor kinect
                 --out ${EYES_OUT}/eyes_kinect --overwrite --face-model ${E2E_OUT}/face_model.glb)
add_test(NAME e2e.eyes_setup_other_body
         COMMAND ${HEADON_TOOL} synth --actor 5 --scenario body-calibration --frames 5 --out ${EYES_OUT}/other_body
                 --overwrite --face-model ${E2E_OUT}/face_model.glb)
set_tests_properties(e2e.eyes_setup_eyes e2e.eyes_setup_body e2e.eyes_setup_background e2e.eyes_setup_kinect
                     e2e.eyes_setup_other_body PROPERTIES FIXTURES_REQUIRED face_model FIXTURES_SETUP eyes_sequences)
add_test(NAME e2e.eyes_setup_proxy
         COMMAND ${HEADON_TOOL} reconstruct --sequence ${EYES_OUT}/body --background ${EYES_OUT}/background
                 --out ${EYES_OUT}/proxy.ply)
add_test(NAME e2e.eyes_setup_other_proxy
         COMMAND ${HEADON_TOOL} reconstruct --sequence ${EYES_OUT}/other_body --background ${EYES_OUT}/background
                 --first 2 --last 2 --out ${EYES_OUT}/other_proxy.ply)
# A copy of the eye sequence whose 2nd colour frame is cut short (the header survives, so the
# sequence opens and the frame fails when it is decoded, after the start search on the first).
add_test(NAME e2e.eyes_setup_truncated
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${EYES_OUT}/eyes -DOUT=${EYES_OUT}/eyes_truncated -DFILE=color/000001.png
                 -DBYTES=2000 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/eyes_truncate_frame.cmake)
set_tests_properties(e2e.eyes_setup_proxy e2e.eyes_setup_other_proxy e2e.eyes_setup_truncated PROPERTIES
                     FIXTURES_REQUIRED eyes_sequences FIXTURES_SETUP eyes_proxy)

# The issue's bar: gaze_class_accuracy ≥ 0.95 (measured 1.0: 54 of 54 scored frames, 1 closed).
# Head pose: measured median 0.09° / 0.49 mm (docs/accuracy.md), held to 0.5° and 3 mm.
headon_e2e(eyes_synth
  COMMAND ${HEADON_TOOL} eyes --sequence ${EYES_OUT}/eyes --proxy ${EYES_OUT}/proxy.ply --body ${EYES_OUT}/body
          --out ${EYES_OUT}/eyedir --groundtruth --json ${EYES_OUT}/eyes.json --picture ${EYES_OUT}/eyes.png
  JSON ${EYES_OUT}/eyes.json
  CHECKS "frames>=60;gaze_class_accuracy>=0.95;gaze_frames_scored>=40;head_rotation_median_deg<=0.5;head_translation_median_mm<=3")
set_tests_properties(e2e.eyes_synth PROPERTIES FIXTURES_REQUIRED eyes_proxy)

# Bad input: one clear message naming the file or the reason, exit status 1, no output folder.
headon_e2e(eyes_missing_proxy EXPECT_FAIL 1 EXPECT_OUTPUT "the proxy mesh '[^']*no_such_proxy.ply' does not exist"
  COMMAND ${HEADON_TOOL} eyes --sequence ${EYES_OUT}/eyes --proxy ${EYES_OUT}/no_such_proxy.ply --out ${EYES_OUT}/never_missing)
headon_e2e(eyes_other_camera EXPECT_FAIL 1 EXPECT_OUTPUT "intrinsics/size differ, an eye sequence of another camera"
  COMMAND ${HEADON_TOOL} eyes --sequence ${EYES_OUT}/eyes_kinect --proxy ${EYES_OUT}/proxy.ply --body ${EYES_OUT}/body
          --out ${EYES_OUT}/never_camera)
headon_e2e(eyes_other_person EXPECT_FAIL 1 EXPECT_OUTPUT "eye sequence does not match the proxy"
  COMMAND ${HEADON_TOOL} eyes --sequence ${EYES_OUT}/eyes --proxy ${EYES_OUT}/other_proxy.ply --out ${EYES_OUT}/never_person)
headon_e2e(eyes_truncated_frame EXPECT_FAIL 1 EXPECT_OUTPUT "color/000001.png': corrupt, truncated"
  COMMAND ${HEADON_TOOL} eyes --sequence ${EYES_OUT}/eyes_truncated --proxy ${EYES_OUT}/proxy.ply --out ${EYES_OUT}/never_truncated)
headon_e2e(eyes_groundtruth_without_body EXPECT_FAIL 2 EXPECT_OUTPUT "--groundtruth needs --body"
  COMMAND ${HEADON_TOOL} eyes --sequence ${EYES_OUT}/eyes --proxy ${EYES_OUT}/proxy.ply --out ${EYES_OUT}/never_gt --groundtruth)
set_tests_properties(e2e.eyes_missing_proxy e2e.eyes_other_camera e2e.eyes_other_person e2e.eyes_truncated_frame
                     PROPERTIES FIXTURES_REQUIRED eyes_proxy)
# None of the refused runs left an output folder (or a hidden partial one) behind.
add_test(NAME e2e.eyes_nothing_left_behind
         COMMAND ${CMAKE_COMMAND} -DDIR=${EYES_OUT} -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/eyes_nothing_left.cmake)
set_tests_properties(e2e.eyes_nothing_left_behind PROPERTIES DEPENDS
  "e2e.eyes_missing_proxy;e2e.eyes_other_camera;e2e.eyes_other_person;e2e.eyes_truncated_frame;e2e.eyes_groundtruth_without_body")
# An --out that is something else (here the proxy's folder, which holds no eyes.json): refused
# before any work, exit status 2, the folder untouched.
headon_e2e(eyes_out_not_an_eye_folder EXPECT_FAIL 2 EXPECT_OUTPUT "exists and is not an eye folder"
  COMMAND ${HEADON_TOOL} eyes --sequence ${EYES_OUT}/eyes --proxy ${EYES_OUT}/proxy.ply --out ${EYES_OUT}/body)
set_tests_properties(e2e.eyes_out_not_an_eye_folder PROPERTIES FIXTURES_REQUIRED eyes_proxy)
