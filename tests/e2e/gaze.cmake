# Gaze and blinks (issue 11, item 3), included from e2e.cmake: a short synthetic performance of an
# actor none of the reported seeds (1–5) is, 40 frames (1.3 s: head turning, talking, a saccade or
# two), evaluated with the truth's landmarks and head pose. The bounds are the worst of seeds 1–5
# (docs/accuracy.md "Gaze and blinks": gaze median 19.5°, pupil mean 4.1 px) plus 25 %: a regression
# guard, far from the issue's 5° bar, which this stage does not meet yet (see there why).
set(GAZE_SYNTH ${E2E_OUT}/gaze_synth)
file(MAKE_DIRECTORY ${GAZE_SYNTH})
add_test(NAME e2e.gaze_synth_performance
         COMMAND ${HEADON_TOOL} synth --actor 6 --scenario performance --frames 40 --out ${GAZE_SYNTH}/perf
                 --overwrite --face-model ${E2E_OUT}/face_model.glb)
set_tests_properties(e2e.gaze_synth_performance PROPERTIES FIXTURES_SETUP gaze_synth FIXTURES_REQUIRED face_model)
headon_e2e(gaze_eval
  COMMAND ${HEADON_TOOL} eval gaze --sequence ${GAZE_SYNTH}/perf --json ${GAZE_SYNTH}/gaze.json
  JSON ${GAZE_SYNTH}/gaze.json
  CHECKS "frames>=40;gaze_scored_frames>=20;gaze_median_deg<=24.4;pupil_px_mean<=5.1;blink_false_positive<=0;no_face_frames<=0")
set_tests_properties(e2e.gaze_eval PROPERTIES FIXTURES_REQUIRED gaze_synth)
# Bad input: an unknown landmark source (usage, 2) and a folder that is not a sequence (input, 1).
headon_e2e(gaze_bad_landmarks EXPECT_FAIL 2 EXPECT_OUTPUT "--landmarks tracker: expected truth or dlib"
  COMMAND ${HEADON_TOOL} eval gaze --sequence ${GAZE_SYNTH}/perf --landmarks tracker)
headon_e2e(gaze_not_a_sequence EXPECT_FAIL 1 EXPECT_OUTPUT "headon eval gaze: .*nowhere"
  COMMAND ${HEADON_TOOL} eval gaze --sequence ${GAZE_SYNTH}/nowhere)
