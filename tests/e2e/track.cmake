# Source tracking (issue 11), included from e2e.cmake after gaze.cmake and eyes.cmake: `headon track`
# on the gaze tests' synthetic performance (actor 6, none of the reported seeds 1–5), 30 frames
# (the torso proxy takes the first 20), dlib's landmarks as a live source would have them. Bounds:
# the issue's bars (head rotation ≤ 1.5°, translation ≤ 5 mm, expression MAE ≤ 0.08, no lost frame),
# which seeds 1–5 meet over 90 frames (docs/accuracy.md "Face tracking": 0.44–1.02°, 0.21–2.22 mm,
# 0.031–0.067); actor 6 here measured 1.24° / 2.66 mm / 0.023 over these 30 frames. Then bad input.
set(TRACK_OUT ${E2E_OUT}/track)
file(MAKE_DIRECTORY ${TRACK_OUT})
headon_e2e(track_synth
  COMMAND ${HEADON_TOOL} track --sequence ${GAZE_SYNTH}/perf --frames 30 --groundtruth --face-model ${E2E_OUT}/face_model.glb
          --out ${TRACK_OUT}/perf.jsonl --json ${TRACK_OUT}/perf.json
  JSON ${TRACK_OUT}/perf.json
  CHECKS "frames>=30;lost_frames<=0;head_rot_median_deg<=1.5;head_trans_median_mm<=5;expr_mae<=0.08;torso_frames>=9")
set_tests_properties(e2e.track_synth PROPERTIES FIXTURES_REQUIRED "gaze_synth;face_model")
# A sequence with no face (the studio's empty scene): every frame marked lost, no crash, exit 0.
headon_e2e(track_no_face
  COMMAND ${HEADON_TOOL} track --sequence ${E2E_OUT}/eyes/background --face-model ${E2E_OUT}/face_model.glb
          --out ${TRACK_OUT}/empty.jsonl --json ${TRACK_OUT}/empty.json
  JSON ${TRACK_OUT}/empty.json CHECKS "frames>=1;face_lost_frames>=1")
set_tests_properties(e2e.track_no_face PROPERTIES FIXTURES_REQUIRED "eyes_sequences;face_model")
headon_e2e(track_bad_landmarks EXPECT_FAIL 2 EXPECT_OUTPUT "--landmarks must be dlib or truth"
  COMMAND ${HEADON_TOOL} track --sequence ${GAZE_SYNTH}/perf --landmarks tracker)
headon_e2e(track_not_a_sequence EXPECT_FAIL 1 EXPECT_OUTPUT "headon track: .*nowhere"
  COMMAND ${HEADON_TOOL} track --sequence ${TRACK_OUT}/nowhere)
# Tracked lines drive a rig: `headon track --rig` writes what `headon render --params` reads (the
# render tests' actor 4 performance, tracked, drives the calibrate tests' rig of the same actor).
add_test(NAME e2e.track_setup_rig_params
         COMMAND ${HEADON_TOOL} track --sequence ${RENDER_OUT}/performance --frames 4 --rig ${CALIB_OUT}/rig
                 --face-model ${E2E_OUT}/face_model.glb --out ${TRACK_OUT}/rig_params.jsonl)
set_tests_properties(e2e.track_setup_rig_params PROPERTIES FIXTURES_REQUIRED "calibrated_rig;render_performance;face_model"
                     FIXTURES_SETUP track_rig_params)
headon_e2e(track_drives_render EXPECT_OUTPUT "rendered 4 frames \\(video-based\\)"
  COMMAND ${HEADON_TOOL} render --rig ${CALIB_OUT}/rig --params ${TRACK_OUT}/rig_params.jsonl --out ${TRACK_OUT}/driven)
set_tests_properties(e2e.track_drives_render PROPERTIES FIXTURES_REQUIRED "calibrated_rig;track_rig_params")
# A corrupt frame mid-way (frame 2's colour cut to 2000 bytes): that frame marked lost, the others
# tracked, every line and the report written, exit 1 naming the file.
add_test(NAME e2e.track_setup_corrupt
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${GAZE_SYNTH}/perf -DOUT=${TRACK_OUT}/corrupt -DFILE=color/000002.png
                 -DBYTES=2000 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/eyes_truncate_frame.cmake)
set_tests_properties(e2e.track_setup_corrupt PROPERTIES FIXTURES_REQUIRED gaze_synth FIXTURES_SETUP track_corrupt)
headon_e2e(track_corrupt_frame EXPECT_FAIL 1 EXPECT_OUTPUT "000002.png.*the frame is marked lost"
  COMMAND ${HEADON_TOOL} track --sequence ${TRACK_OUT}/corrupt --frames 5 --groundtruth --face-model ${E2E_OUT}/face_model.glb
          --out ${TRACK_OUT}/corrupt.jsonl --json ${TRACK_OUT}/corrupt.json
  JSON ${TRACK_OUT}/corrupt.json CHECKS "frames>=5;unreadable_frames==1;lost_frames==1")
set_tests_properties(e2e.track_corrupt_frame PROPERTIES FIXTURES_REQUIRED "track_corrupt;face_model")
# RGB-only mode (--rgb-only: the same actor-6 performance, its depth ignored): the face from dlib's
# 68 landmarks and the photometric term, no torso, gaze as before. Bounds: this actor measured
# 5.22° / 29.1 mm / 0.049 / 1.44 px over these 30 frames (4.35° / 30.4 mm / 0.053 / 1.47 px with the
# landmarks alone: this actor is one the photometric term does not help; docs/accuracy.md "Face
# tracking", RGB-only: the distance is ambiguous without depth, the identity held at the mean), with
# ~15–35 % room for another CPU's float results. Not the issue's RGB-D bars.
headon_e2e(track_rgb_only_synth
  COMMAND ${HEADON_TOOL} track --sequence ${GAZE_SYNTH}/perf --rgb-only --frames 30 --groundtruth
          --face-model ${E2E_OUT}/face_model.glb --out ${TRACK_OUT}/rgb_perf.jsonl --json ${TRACK_OUT}/rgb_perf.json
  JSON ${TRACK_OUT}/rgb_perf.json
  CHECKS "frames>=30;lost_frames<=0;head_rot_median_deg<=6;head_trans_median_mm<=40;expr_mae<=0.065;landmark_px_mean<=2;torso_frames<=0;gaze_scored_frames>=20;photometric_frames>=15")
set_tests_properties(e2e.track_rgb_only_synth PROPERTIES FIXTURES_REQUIRED "gaze_synth;face_model")
# No face, RGB-only: every frame marked lost, no crash, exit 0.
headon_e2e(track_rgb_only_no_face
  COMMAND ${HEADON_TOOL} track --sequence ${E2E_OUT}/eyes/background --rgb-only --face-model ${E2E_OUT}/face_model.glb
          --json ${TRACK_OUT}/rgb_empty.json
  JSON ${TRACK_OUT}/rgb_empty.json CHECKS "frames>=1;face_lost_frames>=1")
set_tests_properties(e2e.track_rgb_only_no_face PROPERTIES FIXTURES_REQUIRED "eyes_sequences;face_model")
# A real video (LivePortrait's d12, 30 frames, converted colour-only, no intrinsics: RGB-only is the
# default and a 60° field of view is assumed): the model's 68 landmarks against dlib's and the jitter
# on still frames. Measured 4.92 px, 0.76 px per frame (dlib's own 1.01) on 7 still frames.
add_test(NAME e2e.track_setup_video
         COMMAND ${HEADON_TOOL} convert --from video ${HEADON_SHARED_DIR}/data/video/d12.mp4 --out ${TRACK_OUT}/video_d12
                 --max-frames 30 --overwrite)
set_tests_properties(e2e.track_setup_video PROPERTIES FIXTURES_SETUP track_video)
headon_e2e(track_rgb_only_video EXPECT_OUTPUT "no colour intrinsics: assuming a 60 deg"
  COMMAND ${HEADON_TOOL} track --sequence ${TRACK_OUT}/video_d12 --face-model ${E2E_OUT}/face_model.glb
          --out ${TRACK_OUT}/video_d12.jsonl --json ${TRACK_OUT}/video_d12.json --overlay ${TRACK_OUT}/video_d12_overlay.mp4
  JSON ${TRACK_OUT}/video_d12.json
  CHECKS "frames>=30;face_lost_frames<=0;landmark_px_mean<=6;still_frames>=3;jitter_px_still<=1")
set_tests_properties(e2e.track_rgb_only_video PROPERTIES FIXTURES_REQUIRED "track_video;face_model")
