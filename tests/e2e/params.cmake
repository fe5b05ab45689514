# `headon params` (compute/vbr/groundtruth_params.h, docs/formats.md "Render parameters") on the rig of
# e2e.calibrate_synth (actor 4) and its 60-frame eye recording. In the eye calibration head and torso
# move together, rigidly, relative to the rest (body frame 0): whatever the rig's skeleton, the chain
# reaches the head exactly, so a residual above 0.000 mm means the part motions are composed wrongly.
# Included from e2e.cmake after calibrate.cmake, whose rig and recordings it reuses.
set(PARAMS_OUT ${E2E_OUT}/params)
file(MAKE_DIRECTORY ${PARAMS_OUT})
headon_e2e(params_synth EXPECT_OUTPUT "params: 60 frames .*mean 0\\.000 mm, median 0\\.000, max 0\\.000"
  COMMAND ${HEADON_TOOL} params --groundtruth ${CALIB_OUT}/eyes --rig ${CALIB_OUT}/rig
          --out ${PARAMS_OUT}/eyes.jsonl)
# Bad input: a sequence without the studio's poses (the empty scene), a missing option.
headon_e2e(params_without_truth EXPECT_FAIL 1 EXPECT_OUTPUT "sequence '[^']*background'"
  COMMAND ${HEADON_TOOL} params --groundtruth ${TSDF_SYNTH}/background --rig ${CALIB_OUT}/rig --out ${PARAMS_OUT}/never.jsonl)
headon_e2e(params_missing_out EXPECT_FAIL 2 EXPECT_OUTPUT "usage: headon params"
  COMMAND ${HEADON_TOOL} params --groundtruth ${CALIB_OUT}/eyes --rig ${CALIB_OUT}/rig)
set_tests_properties(e2e.params_synth e2e.params_without_truth e2e.params_missing_out PROPERTIES
                     FIXTURES_REQUIRED "calibrated_rig;tsdf_synth;calibrate_eyes")
