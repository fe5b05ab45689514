# `headon eval torso` (issue 11 item 2, compute/body/torso_eval.h, docs/accuracy.md "Torso tracking"):
# a 30-frame synthetic performance of actor 6 (not one of the seeds the defaults were chosen on), the
# proxy from its first 10 frames, 20 frames tracked against the truth; then bad input. Included from
# e2e.cmake; reuses the face model of e2e.model_convert and the Biwi sequence of tsdf.cmake.
set(TORSO_OUT ${E2E_OUT}/torso)
file(MAKE_DIRECTORY ${TORSO_OUT})
add_test(NAME e2e.torso_setup_performance
         COMMAND ${HEADON_TOOL} synth --actor 6 --scenario performance --frames 30 --out ${TORSO_OUT}/performance
                 --overwrite --face-model ${E2E_OUT}/face_model.glb)
set_tests_properties(e2e.torso_setup_performance PROPERTIES FIXTURES_REQUIRED face_model FIXTURES_SETUP torso_performance)
# Limits: this clip measured 1.04° / 1.57 mm (median rotation / translation error); the first 30
# frames of seeds 1–5 run the same way gave 2.28 / 1.43 / 0.45 / 1.37° and 2.9 / 2.2 / 0.7 / 1.2 mm,
# (seed 3 wears a V-neck too) and 4.77° / 8.8 mm for seed 5, whose V-neck's skin (it moves with the
# head) lies below the cut (docs/accuracy.md). Held: 2.5° and 4 mm, above every seed but seed 5. The truth turns only
# 0.14° in this clip, so this check cannot tell a frozen track from a good one; the GPU test
# TorsoTracking.RecoversAKnownTorsoMotion does that.
headon_e2e(torso_eval_synth
  COMMAND ${HEADON_TOOL} eval torso --sequence ${TORSO_OUT}/performance --calibration-frames 10
          --json ${TORSO_OUT}/eval.json --overlay ${TORSO_OUT}/overlay.jpg
  JSON ${TORSO_OUT}/eval.json
  CHECKS "calibration_frames==10;tracked_frames==20;lost_frames==0;proxy_pixels>=20000;torso_rot_median_deg<=2.5;torso_trans_median_mm<=4")
set_tests_properties(e2e.torso_eval_synth PROPERTIES FIXTURES_REQUIRED torso_performance)
# Bad input: no such sequence; too few frames for the proxy; a sequence without landmarks_2d (Biwi)
# asked for the truth's neck line; a bad --neck; an absurd --calibration-frames.
headon_e2e(torso_missing_sequence EXPECT_FAIL 1 EXPECT_OUTPUT "eval torso: sequence '[^']*/no_such_sequence': no such directory"
  COMMAND ${HEADON_TOOL} eval torso --sequence ${TORSO_OUT}/no_such_sequence)
headon_e2e(torso_too_few_frames EXPECT_FAIL 1 EXPECT_OUTPUT "has 30 frames: the proxy takes 40 and at least one more is needed"
  COMMAND ${HEADON_TOOL} eval torso --sequence ${TORSO_OUT}/performance --calibration-frames 40)
set_tests_properties(e2e.torso_too_few_frames PROPERTIES FIXTURES_REQUIRED torso_performance)
headon_e2e(torso_no_landmarks EXPECT_FAIL 1 EXPECT_OUTPUT "frame 0: no 'landmarks_2d' in the ground truth \\(try --neck dlib\\)"
  COMMAND ${HEADON_TOOL} eval torso --sequence ${E2E_OUT}/biwi_sequence --calibration-frames 2)
set_tests_properties(e2e.torso_no_landmarks PROPERTIES FIXTURES_REQUIRED biwi_sequence)
headon_e2e(torso_bad_neck EXPECT_FAIL 2 EXPECT_OUTPUT "--neck takes truth or dlib, not 'chin'"
  COMMAND ${HEADON_TOOL} eval torso --sequence ${TORSO_OUT}/performance --neck chin)
headon_e2e(torso_bad_calibration_frames EXPECT_FAIL 2 EXPECT_OUTPUT "--calibration-frames '0' is out of range"
  COMMAND ${HEADON_TOOL} eval torso --sequence ${TORSO_OUT}/performance --calibration-frames 0)
