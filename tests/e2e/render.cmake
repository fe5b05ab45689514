# `headon render`, `headon eval render` (compute/vbr, docs/accuracy.md "Video-based rendering") on the
# rig of e2e.calibrate_synth (actor 4, 30-frame body calibration): self-reenactment of 8 frames of
# the same actor's performance from its ground truth, then bad input. Included from e2e.cmake after
# calibrate.cmake and params.cmake, whose rig it reuses.
set(RENDER_OUT ${E2E_OUT}/render)
file(MAKE_DIRECTORY ${RENDER_OUT})
add_test(NAME e2e.render_setup_performance
         COMMAND ${HEADON_TOOL} synth --actor 4 --scenario performance --frames 8 --out ${RENDER_OUT}/performance
                 --overwrite --face-model ${E2E_OUT}/face_model.glb)
add_test(NAME e2e.render_setup_old_rig
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${CALIB_OUT}/rig -DOUT=${RENDER_OUT}/rig_v1 -DMODE=version
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/render_break_rig.cmake)
add_test(NAME e2e.render_setup_truncated_keyframes
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${CALIB_OUT}/rig -DOUT=${RENDER_OUT}/rig_truncated -DMODE=keyframes
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/render_break_rig.cmake)
set_tests_properties(e2e.render_setup_performance PROPERTIES FIXTURES_REQUIRED face_model FIXTURES_SETUP render_performance)
set_tests_properties(e2e.render_setup_old_rig e2e.render_setup_truncated_keyframes PROPERTIES
                     FIXTURES_REQUIRED calibrated_rig FIXTURES_SETUP render_broken_rigs)
# The performance's truth as a parameter file (e2e.params' format), and one whose frame lacks its
# fields (written at configure time).
add_test(NAME e2e.render_setup_params
         COMMAND ${HEADON_TOOL} params --groundtruth ${RENDER_OUT}/performance --rig ${CALIB_OUT}/rig --out ${RENDER_OUT}/performance.jsonl)
set_tests_properties(e2e.render_setup_params PROPERTIES FIXTURES_REQUIRED "calibrated_rig;render_performance"
                     FIXTURES_SETUP render_params)
file(WRITE ${RENDER_OUT}/missing_field.jsonl "{\"frame\": 0, \"timestamp_us\": 0}\n")

# Issue 10's bar, l2 ≤ 0.04, is NOT held yet: this rig scores 0.044 (seeds 1–5 of the 100-frame
# calibrations 0.047–0.060, docs/accuracy.md "Video-based rendering": the sensor noise of two
# independent frames alone is ~0.021, the face's mouth interior and gaze wait for issue 12's
# insertion). Held here: the level measured when this test was written (0.0444, baseline 0.0722,
# SSIM 0.80) with a margin, and "clearly below the baseline".
headon_e2e(render_eval_synth
  COMMAND ${HEADON_TOOL} eval render --rig ${CALIB_OUT}/rig --groundtruth ${RENDER_OUT}/performance
          --json ${RENDER_OUT}/eval.json --side-by-side ${RENDER_OUT}/side_by_side.png
  JSON ${RENDER_OUT}/eval.json CHECKS "frames>=8;l2_mean<=0.05;l2_below_baseline>=0.02;ssim>=0.75")
headon_e2e(render_video EXPECT_OUTPUT "rendered 8 frames \\(video-based\\)"
  COMMAND ${HEADON_TOOL} render --rig ${CALIB_OUT}/rig --groundtruth ${RENDER_OUT}/performance --out ${RENDER_OUT}/performance.mp4)
# The same frames through the parameter file, as the mesh baseline into PNGs.
headon_e2e(render_params_baseline EXPECT_OUTPUT "rendered 8 frames \\(mesh baseline\\)"
  COMMAND ${HEADON_TOOL} render --rig ${CALIB_OUT}/rig --params ${RENDER_OUT}/performance.jsonl --baseline mesh
          --out ${RENDER_OUT}/baseline_frames)
set_tests_properties(e2e.render_eval_synth e2e.render_video e2e.render_params_baseline PROPERTIES
                     FIXTURES_REQUIRED "calibrated_rig;render_performance;render_params")

# Bad input: one clear message naming the file (and line), exit status 1, nothing written.
headon_e2e(render_old_rig EXPECT_FAIL 1 EXPECT_OUTPUT "rig_v1/rig.json' has version 1; this build reads version 2"
  COMMAND ${HEADON_TOOL} render --rig ${RENDER_OUT}/rig_v1 --groundtruth ${RENDER_OUT}/performance --out ${RENDER_OUT}/never_old.mp4)
headon_e2e(render_missing_field EXPECT_FAIL 1 EXPECT_OUTPUT "missing_field.jsonl' line 1: '[a-z_.]+' is missing"
  COMMAND ${HEADON_TOOL} render --rig ${CALIB_OUT}/rig --params ${RENDER_OUT}/missing_field.jsonl --out ${RENDER_OUT}/never_params)
headon_e2e(render_truncated_keyframe EXPECT_FAIL 1 EXPECT_OUTPUT "rig_truncated/keyframes/[0-9]+\\.png'"
  COMMAND ${HEADON_TOOL} render --rig ${RENDER_OUT}/rig_truncated --groundtruth ${RENDER_OUT}/performance
          --out ${RENDER_OUT}/never_truncated.mp4)
set_tests_properties(e2e.render_old_rig e2e.render_missing_field e2e.render_truncated_keyframe PROPERTIES
                     FIXTURES_REQUIRED "calibrated_rig;render_performance;render_broken_rigs")
add_test(NAME e2e.render_nothing_left_behind
         COMMAND ${CMAKE_COMMAND} -DDIR=${RENDER_OUT} -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/eyes_nothing_left.cmake)
set_tests_properties(e2e.render_nothing_left_behind PROPERTIES DEPENDS
  "e2e.render_old_rig;e2e.render_missing_field;e2e.render_truncated_keyframe")
