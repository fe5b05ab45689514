# Number options (issue 15): a value that is not a number, has trailing junk or lies outside the
# option's range stops the command with exit status 2 (a bad argument, as every refused option)
# and one line naming the option, the text, the reason and the accepted range. The whole output
# must be that line: no device is opened and no input read first — the sequences named here do
# not even exist, and with a device opened the device line would be printed too.
set(NEVER ${E2E_OUT}/no_such_sequence)
headon_e2e(reconstruct_voxel_not_a_number EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} reconstruct --sequence ${NEVER} --out ${E2E_OUT}/never.ply --voxel abc
  EXPECT_OUTPUT "^headon reconstruct: --voxel 'abc' is not a number; expected a number in \\[0\\.0005, 0\\.1\\] m.$")
headon_e2e(reconstruct_voxel_trailing_junk EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} reconstruct --sequence ${NEVER} --out ${E2E_OUT}/never.ply --voxel 0.01x
  EXPECT_OUTPUT "^headon reconstruct: --voxel '0\\.01x' is not a number; expected a number in \\[0\\.0005, 0\\.1\\] m.$")
headon_e2e(reconstruct_voxel_out_of_range EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} reconstruct --sequence ${NEVER} --out ${E2E_OUT}/never.ply --voxel 0.5
  EXPECT_OUTPUT "^headon reconstruct: --voxel '0\\.5' is out of range; expected a number in \\[0\\.0005, 0\\.1\\] m.$")
headon_e2e(bench_tsdf_negative_max_depth EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} bench --tsdf --sequence ${NEVER} --max-depth -1
  EXPECT_OUTPUT "^headon bench: --max-depth '-1' is out of range; expected a number in \\(0\\.1, 20\\] m.$")
headon_e2e(odometry_fractional_frame EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} odometry --sequence ${NEVER} --first 1.5
  EXPECT_OUTPUT "^headon odometry: --first '1\\.5' is not an integer; expected an integer in 0 \\.\\. 10000000.$")
# `bench --help` prints the usage of every mode and exits 0, as the other subcommands' --help.
headon_e2e(bench_help
  COMMAND ${HEADON_TOOL} bench --help
  EXPECT_OUTPUT "usage: headon bench.*--tsdf.*--max-depth M.*--synth.*--capture")
