# TSDF fusion and frame-to-model tracking (issue 5), included from e2e.cmake.

# 7-Scenes redkitchen frames 0–99 tracked against the fused model (1 cm voxels): ATE ≤ 2.0 cm
# (issue 5; frame-to-frame point-to-plane on the same frames gets 2.06 cm, docs/reconstruction.md).
headon_e2e(odometry_frame_to_model
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --first 0 --last 99 --mode frame-to-model
          --json ${E2E_OUT}/odometry_f2m.json
  JSON ${E2E_OUT}/odometry_f2m.json CHECKS "frames>=100;ate_rmse_m<=0.020;unaligned_rmse_m<=0.020")
# A volume too small for the scene: a clear error naming the capacity, non-zero exit.
headon_e2e(odometry_frame_to_model_full EXPECT_FAIL EXPECT_OUTPUT "volume is full: all 256 blocks"
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} --first 0 --last 3 --mode frame-to-model
          --max-blocks 256)
