# `headon skeleton` (compute/body, docs/accuracy.md "Skeleton and skinning"): joints placed on the
# proxy that e2e.reconstruct_synth fuses from the 30-frame synthetic actor 4, from the face fit that
# e2e.fit_face_synth writes, against the studio's skeleton; and bad input. Included from e2e.cmake.
set_tests_properties(e2e.fit_face_synth PROPERTIES FIXTURES_SETUP face_fit_synth)

# The issue's bar: the three joints' mean error ≤ 10 mm (measured 8.3 mm: torso 10.3, neck 10.2, head 4.4;
# seeds 2, 3, 5 and 8 of the 100-frame calibrations miss it, docs/accuracy.md "Skeleton and skinning").
headon_e2e(skeleton_synth
  COMMAND ${HEADON_TOOL} skeleton --sequence ${TSDF_SYNTH}/body --proxy ${TSDF_SYNTH}/mesh.ply
          --fit ${TSDF_SYNTH}/fit_face.json --face-model ${E2E_OUT}/face_model.glb --groundtruth
          --json ${TSDF_SYNTH}/skeleton.json --picture ${TSDF_SYNTH}/skeleton.png
  JSON ${TSDF_SYNTH}/skeleton.json CHECKS "joint_error_mm<=10;skinned_vertices>=1000")
set_tests_properties(e2e.skeleton_synth PROPERTIES FIXTURES_REQUIRED "face_fit_synth;face_model")

# Bad input: a fit file that is not there, one that is truncated, one without the pose; no --fit.
set(SKELETON_OUT ${E2E_OUT}/skeleton)
file(MAKE_DIRECTORY ${SKELETON_OUT})
file(WRITE ${SKELETON_OUT}/truncated.json "{\"model_to_proxy\": [[1, 0, 0, 0], [0, 1")
file(WRITE ${SKELETON_OUT}/no_pose.json "{\"identity\": [], \"expression\": [], \"frontal_frame\": 0}")
headon_e2e(skeleton_missing_fit EXPECT_FAIL 1 EXPECT_OUTPUT "face fit '[^']*/no_such_fit.json' does not exist"
  COMMAND ${HEADON_TOOL} skeleton --sequence ${TSDF_SYNTH}/body --proxy ${TSDF_SYNTH}/mesh.ply
          --fit ${SKELETON_OUT}/no_such_fit.json --face-model ${E2E_OUT}/face_model.glb --json ${SKELETON_OUT}/missing.json)
headon_e2e(skeleton_truncated_fit EXPECT_FAIL 1 EXPECT_OUTPUT "'[^']*/truncated.json' is not a JSON object"
  COMMAND ${HEADON_TOOL} skeleton --sequence ${TSDF_SYNTH}/body --proxy ${TSDF_SYNTH}/mesh.ply
          --fit ${SKELETON_OUT}/truncated.json --face-model ${E2E_OUT}/face_model.glb)
headon_e2e(skeleton_fit_without_pose EXPECT_FAIL 1 EXPECT_OUTPUT "'[^']*/no_pose.json' has no 'model_to_proxy'"
  COMMAND ${HEADON_TOOL} skeleton --sequence ${TSDF_SYNTH}/body --proxy ${TSDF_SYNTH}/mesh.ply
          --fit ${SKELETON_OUT}/no_pose.json --face-model ${E2E_OUT}/face_model.glb)
set_tests_properties(e2e.skeleton_missing_fit e2e.skeleton_truncated_fit e2e.skeleton_fit_without_pose
                     PROPERTIES FIXTURES_REQUIRED "tsdf_proxy;face_model")
headon_e2e(skeleton_no_fit EXPECT_FAIL 2 EXPECT_OUTPUT "--fit FIT.json are required"
  COMMAND ${HEADON_TOOL} skeleton --sequence ${TSDF_SYNTH}/body --proxy ${TSDF_SYNTH}/mesh.ply)
