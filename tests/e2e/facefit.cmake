# `headon fit-face` (compute/facefit, docs/accuracy.md "Face fit"): the face model fitted on the GPU to
# the proxy that e2e.reconstruct_synth fuses from the 30-frame synthetic actor 4, against the studio's
# ground truth, and bad input. Included from e2e.cmake.
set_tests_properties(e2e.reconstruct_synth PROPERTIES FIXTURES_SETUP tsdf_proxy)

# The issue's bars (face ≤ 2 mm mean over the narrow face area, landmarks ≤ 2 px in the frontal frame;
# measured 1.26 mm and 0.39 px, 51 landmarks lifted, 19 accepted LM steps; 1.77 mm, 0.59 px with the
# expression prior at 5).
headon_e2e(fit_face_synth
  COMMAND ${HEADON_TOOL} fit-face --sequence ${TSDF_SYNTH}/body --proxy ${TSDF_SYNTH}/mesh.ply
          --face-model ${E2E_OUT}/face_model.glb --groundtruth --json ${TSDF_SYNTH}/fit_face.json
          --picture ${TSDF_SYNTH}/fit_face.png
  JSON ${TSDF_SYNTH}/fit_face.json
  CHECKS "landmarks_lifted>=45;face_fit_mean_mm<=2;landmark_reproj_px<=2;failed_solves<=0;accepted_steps>=5")
set_tests_properties(e2e.fit_face_synth PROPERTIES FIXTURES_REQUIRED "tsdf_proxy;face_model")

# A body sequence with no face (the empty scene, whose timestamps match the proxy's poses).
headon_e2e(fit_face_no_face EXPECT_FAIL 1 EXPECT_OUTPUT "no face found in '[^']*/background' .*must show the face"
  COMMAND ${HEADON_TOOL} fit-face --sequence ${TSDF_SYNTH}/background --proxy ${TSDF_SYNTH}/mesh.ply
          --face-model ${E2E_OUT}/face_model.glb)
set_tests_properties(e2e.fit_face_no_face PROPERTIES FIXTURES_REQUIRED "tsdf_proxy;face_model")
# A proxy that is not there, and one fused from another recording (its poses' timestamps are not the
# sequence's): a one-triangle PLY written here, with a pose at t = 1000 s.
set(FIT_FACE_OUT ${E2E_OUT}/fit_face)
file(MAKE_DIRECTORY ${FIT_FACE_OUT})
file(WRITE ${FIT_FACE_OUT}/elsewhere.ply "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 1\n0.1 0 1\n0 0.1 1\n3 0 1 2\n")
file(WRITE ${FIT_FACE_OUT}/elsewhere.poses.txt "1000.0 0 0 0 0 0 0 1\n")
headon_e2e(fit_face_missing_proxy EXPECT_FAIL 1 EXPECT_OUTPUT "PLY file '[^']*/no_such_mesh.ply' does not exist"
  COMMAND ${HEADON_TOOL} fit-face --sequence ${TSDF_SYNTH}/body --proxy ${TSDF_SYNTH}/no_such_mesh.ply
          --face-model ${E2E_OUT}/face_model.glb)
set_tests_properties(e2e.fit_face_missing_proxy PROPERTIES FIXTURES_REQUIRED tsdf_synth)
headon_e2e(fit_face_other_sequence EXPECT_FAIL 1 EXPECT_OUTPUT "has no pose at a timestamp of .*fused from another sequence"
  COMMAND ${HEADON_TOOL} fit-face --sequence ${TSDF_SYNTH}/body --proxy ${FIT_FACE_OUT}/elsewhere.ply
          --face-model ${E2E_OUT}/face_model.glb)
set_tests_properties(e2e.fit_face_other_sequence PROPERTIES FIXTURES_REQUIRED tsdf_synth)

# Real data: the five Biwi frames' proxy (e2e.reconstruct_biwi), fitted and pictured. No shape ground
# truth exists for it; the checks are that the landmarks land on the proxy and the fit keeps a good
# part of the face on it (measured: 50 lifted, 959 of 2,406 dense constraints kept; Biwi's
# depth_to_color is unknown, so the colour camera is taken as the depth camera and the landmarks land
# ~8 mm off). The guard moved from 1,000 to 900 with the expression prior's change 5 → 500 (which
# brought every synthetic actor under 2 mm, docs/accuracy.md "Face fit"): the firmer prior holds the
# calibration's neutral face, and this real face, fitted from landmarks 8 mm off, kept 1,026 before.
set_tests_properties(e2e.reconstruct_biwi PROPERTIES FIXTURES_SETUP biwi_mesh)
headon_e2e(fit_face_biwi
  COMMAND ${HEADON_TOOL} fit-face --sequence ${E2E_OUT}/biwi_sequence --proxy ${E2E_OUT}/biwi_mesh.ply
          --face-model ${E2E_OUT}/face_model.glb --json ${FIT_FACE_OUT}/biwi.json --picture ${FIT_FACE_OUT}/biwi.png
  JSON ${FIT_FACE_OUT}/biwi.json CHECKS "landmarks_lifted>=40;dense_kept>=900;failed_solves<=0")
set_tests_properties(e2e.fit_face_biwi PROPERTIES FIXTURES_REQUIRED "biwi_mesh;face_model")
headon_e2e(fit_face_bad_stride EXPECT_FAIL 2 EXPECT_OUTPUT "--stride"
  COMMAND ${HEADON_TOOL} fit-face --sequence ${TSDF_SYNTH}/body --proxy ${TSDF_SYNTH}/mesh.ply --stride 0)
