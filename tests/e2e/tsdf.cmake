# TSDF fusion and frame-to-model tracking (issue 5), included from e2e.cmake.

# 7-Scenes redkitchen frames 0–99 tracked against the fused model (1 cm voxels): measured ATE
# 0.894 cm, unaligned 1.285 cm (docs/reconstruction.md), held to those plus 20 % as the
# frame-to-frame runs are (e2e.cmake says why); issue 5's own bar was 2.0 cm.
headon_e2e(odometry_frame_to_model
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --first 0 --last 99 --mode frame-to-model
          --json ${E2E_OUT}/odometry_f2m.json
  JSON ${E2E_OUT}/odometry_f2m.json CHECKS "frames>=100;ate_rmse_m<=0.0107;unaligned_rmse_m<=0.0154")
# A volume too small for the scene: a clear error naming the capacity, exit status 1.
headon_e2e(odometry_frame_to_model_full EXPECT_FAIL 1 EXPECT_OUTPUT "the volume is full: all 256 blocks are allocated"
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --first 0 --last 3 --mode frame-to-model
          --max-blocks 256)

# The five Biwi frames (a near-static head and torso) fuse into a head-and-shoulders mesh at 4 mm.
add_test(NAME e2e.reconstruct_biwi_convert
         COMMAND ${HEADON_TOOL} convert --from biwi ${HEADON_SHARED_DIR}/data/rgbd/biwi_seq01
                 --out ${E2E_OUT}/biwi_sequence --overwrite)
set_tests_properties(e2e.reconstruct_biwi_convert PROPERTIES FIXTURES_SETUP biwi_sequence)
headon_e2e(reconstruct_biwi
  COMMAND ${HEADON_TOOL} reconstruct --sequence ${E2E_OUT}/biwi_sequence --out ${E2E_OUT}/biwi_mesh.ply
          --voxel 0.004 --max-depth 1.5 --json ${E2E_OUT}/reconstruct_biwi.json
  JSON ${E2E_OUT}/reconstruct_biwi.json CHECKS "frames>=5;triangles>=20000;blocks>=300;blocks<=2000")
set_tests_properties(e2e.reconstruct_biwi PROPERTIES FIXTURES_REQUIRED biwi_sequence)
headon_e2e(reconstruct_bad_extension EXPECT_FAIL 2 EXPECT_OUTPUT "--out must end in .ply or .glb, got '[^']*/mesh.obj'"
  COMMAND ${HEADON_TOOL} reconstruct --sequence ${E2E_OUT}/biwi_sequence --out ${E2E_OUT}/mesh.obj)

# A short synthetic body-calibration (actor 4, 30 frames: the whole −90° → +90° swivel in ~6° steps)
# and its empty scene, fused at 4 mm with the foreground by background subtraction and evaluated
# against the ground truth with the issue's thresholds (measured: 0.38 / 0.98 mm, completeness
# 0.88 / 2.90 mm, 0.123° / 1.68 mm; docs/reconstruction.md).
set(TSDF_SYNTH ${E2E_OUT}/tsdf_synth)
file(MAKE_DIRECTORY ${TSDF_SYNTH})
add_test(NAME e2e.reconstruct_synth_body
         COMMAND ${HEADON_TOOL} synth --actor 4 --scenario body-calibration --frames 30 --out ${TSDF_SYNTH}/body
                 --overwrite --face-model ${E2E_OUT}/face_model.glb)
add_test(NAME e2e.reconstruct_synth_background
         COMMAND ${HEADON_TOOL} synth --actor 4 --scenario background --frames 1 --out ${TSDF_SYNTH}/background
                 --overwrite --face-model ${E2E_OUT}/face_model.glb)
set_tests_properties(e2e.reconstruct_synth_body e2e.reconstruct_synth_background PROPERTIES
                     FIXTURES_SETUP tsdf_synth FIXTURES_REQUIRED face_model)
headon_e2e(reconstruct_synth
  COMMAND ${HEADON_TOOL} reconstruct --sequence ${TSDF_SYNTH}/body --background ${TSDF_SYNTH}/background
          --out ${TSDF_SYNTH}/mesh.ply --voxel 0.004 --groundtruth --json ${TSDF_SYNTH}/reconstruct.json
  JSON ${TSDF_SYNTH}/reconstruct.json
  CHECKS "frames>=30;surface_mean_mm<=2;surface_p95_mm<=5;completeness_mean_mm<=2;completeness_p95_mm<=5;pose_rot_median_deg<=0.5;pose_trans_median_mm<=2;groundtruth_vertices_seen>=5000")
set_tests_properties(e2e.reconstruct_synth PROPERTIES FIXTURES_REQUIRED tsdf_synth)
# --groundtruth on a sequence without a torso pose (Biwi has head poses only): a clear error.
headon_e2e(reconstruct_groundtruth_missing EXPECT_FAIL 1 EXPECT_OUTPUT "groundtruth.json: frame 0 has no torso_pose"
  COMMAND ${HEADON_TOOL} reconstruct --sequence ${E2E_OUT}/biwi_sequence --out ${E2E_OUT}/biwi_gt.ply
          --max-depth 1.5 --groundtruth)
set_tests_properties(e2e.reconstruct_groundtruth_missing PROPERTIES FIXTURES_REQUIRED biwi_sequence)
# Bad input before any work: a missing --background sequence, an --out folder that does not exist.
headon_e2e(reconstruct_missing_background EXPECT_FAIL 1 EXPECT_OUTPUT "--background: [^']*'[^']*/no_such_background': no such directory"
  COMMAND ${HEADON_TOOL} reconstruct --sequence ${E2E_OUT}/biwi_sequence --out ${E2E_OUT}/biwi_bg.ply
          --background ${E2E_OUT}/no_such_background)
set_tests_properties(e2e.reconstruct_missing_background PROPERTIES FIXTURES_REQUIRED biwi_sequence)
headon_e2e(reconstruct_missing_out_folder EXPECT_FAIL 2 EXPECT_OUTPUT "--out: the folder '[^']*/no_such_folder' does not exist"
  COMMAND ${HEADON_TOOL} reconstruct --sequence ${E2E_OUT}/biwi_sequence --out ${E2E_OUT}/no_such_folder/mesh.ply)
