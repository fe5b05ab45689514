# `headon transfer` (compute/transfer, docs/accuracy.md "Blendshape transfer"): the face model's
# expressions carried onto the proxy that e2e.reconstruct_synth fuses from the 30-frame synthetic
# actor 4, with the fit e2e.fit_face_synth writes, against the studio's ground truth; and bad input.
# Included from e2e.cmake after facefit.cmake.
set_tests_properties(e2e.fit_face_synth PROPERTIES FIXTURES_SETUP fit_face_json)

# Bars (measured here: Δ error 0.041 mm mean over targets, 6.5 % of the true displacement,
# coverage 0.80, the proxy at jawOpen 0.56 mm from the true face against 4.02 undeformed, 7,122
# vertices morphed). Over the unseen actors 1–5, 7, 8 (docs/accuracy.md) the figures range
# 0.031–0.082 mm, 4.5–11.4 %, 0.79–0.83 and 0.54–0.73 mm, the worst with a 2.56 mm face fit;
# the bars sit above that range so that a fit within the issue's 2 mm passes whatever the seed.
headon_e2e(transfer_synth
  COMMAND ${HEADON_TOOL} transfer --proxy ${TSDF_SYNTH}/mesh.ply --fit ${TSDF_SYNTH}/fit_face.json
          --face-model ${E2E_OUT}/face_model.glb --sequence ${TSDF_SYNTH}/body --groundtruth
          --json ${TSDF_SYNTH}/transfer.json --mesh-out ${TSDF_SYNTH}/transfer_jaw_open.ply --expression jawOpen=1
  JSON ${TSDF_SYNTH}/transfer.json
  CHECKS "targets>=53;morphed_vertices>=3000;transfer_delta_error_mm<=0.1;transfer_delta_relative<=0.15;transfer_coverage>=0.75;deformed_jaw_open_mm<=1")
set_tests_properties(e2e.transfer_synth PROPERTIES FIXTURES_REQUIRED "tsdf_proxy;face_model;fit_face_json")

# A fit that does not lie on this proxy (the mean face 1 m in front of it), and a fit file that is not there.
set(TRANSFER_OUT ${E2E_OUT}/transfer)
file(MAKE_DIRECTORY ${TRANSFER_OUT})
string(REPEAT "0," 99 identity_zeros)
string(REPEAT "0," 52 expression_zeros)
file(WRITE ${TRANSFER_OUT}/elsewhere_fit.json
     "{\"model_to_proxy\": [[1,0,0,0],[0,1,0,0],[0,0,1,2],[0,0,0,1]], \"identity\": [${identity_zeros}0], "
     "\"expression\": [${expression_zeros}0]}\n")
headon_e2e(transfer_other_proxy EXPECT_FAIL 1 EXPECT_OUTPUT "fit does not lie on this proxy .*another one"
  COMMAND ${HEADON_TOOL} transfer --proxy ${TSDF_SYNTH}/mesh.ply --fit ${TRANSFER_OUT}/elsewhere_fit.json
          --face-model ${E2E_OUT}/face_model.glb)
set_tests_properties(e2e.transfer_other_proxy PROPERTIES FIXTURES_REQUIRED "tsdf_proxy;face_model")
headon_e2e(transfer_missing_fit EXPECT_FAIL 1 EXPECT_OUTPUT "face fit '[^']*/no_such_fit.json' does not exist"
  COMMAND ${HEADON_TOOL} transfer --proxy ${TSDF_SYNTH}/mesh.ply --fit ${TRANSFER_OUT}/no_such_fit.json
          --face-model ${E2E_OUT}/face_model.glb)
set_tests_properties(e2e.transfer_missing_fit PROPERTIES FIXTURES_REQUIRED "tsdf_proxy;face_model")
headon_e2e(transfer_bad_distance EXPECT_FAIL 2 EXPECT_OUTPUT "--max-distance-mm"
  COMMAND ${HEADON_TOOL} transfer --proxy ${TSDF_SYNTH}/mesh.ply --fit ${TRANSFER_OUT}/elsewhere_fit.json --max-distance-mm 0)
