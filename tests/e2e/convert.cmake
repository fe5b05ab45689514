# `headon convert`: every dataset in ../shared/data/rgbd and a video become sequence folders
# (under the build tree, never ../shared) that read back bit-exact (--verify compares every pixel,
# timestamp and pose with the source), and odometry on the converted 7-Scenes folder gives the
# same result as on the original layout. Included from e2e.cmake (uses headon_e2e, HEADON_TOOL).
set(RGBD ${HEADON_SHARED_DIR}/data/rgbd)
set(SEQUENCES ${E2E_OUT}/sequences)
file(MAKE_DIRECTORY ${SEQUENCES})

# name, kind, source, extra options, checks
function(headon_convert_e2e name kind source)
  cmake_parse_arguments(C "" "" "OPTIONS;CHECKS" ${ARGN})
  headon_e2e(convert_${name}
    COMMAND ${HEADON_TOOL} convert --from ${kind} ${source} --out ${SEQUENCES}/${name} --overwrite --verify
            --json ${SEQUENCES}/${name}.json ${C_OPTIONS}
    JSON ${SEQUENCES}/${name}.json CHECKS "mismatches<=0;${C_CHECKS}")
  set_tests_properties(e2e.convert_${name} PROPERTIES FIXTURES_SETUP converted_${name})
endfunction()

# 7-Scenes redkitchen 0–99: JPEG colour copied, depth copied, 100 KinectFusion poses.
headon_convert_e2e(7scenes 7scenes ${SEVEN_SCENES} CHECKS "frames>=100;verified_frames>=100;camera_poses>=100")
# Biwi sequence 01, five frames; head poses for the four that the CSV covers (frame offset 3).
headon_convert_e2e(biwi biwi ${RGBD}/biwi_seq01 CHECKS "frames>=5;verified_frames>=5;head_poses>=4")
# Redwood / ICL-NUIM frames of Open3D's test data with trajectory.log poses.
headon_convert_e2e(redwood redwood ${RGBD}/open3d_testdata CHECKS "frames>=5;verified_frames>=5;camera_poses>=5")
# TUM fr3/sitting_xyz index files: 1219 associated pairs, but only one colour image is stored.
headon_convert_e2e(tum tum ${RGBD}/tum_fr3_sitting_xyz_meta OPTIONS --skip-missing
  CHECKS "frames>=1;frames<=1;verified_frames>=1")
headon_e2e(convert_tum_missing_images EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} convert --from tum ${RGBD}/tum_fr3_sitting_xyz_meta --out ${SEQUENCES}/tum_strict
  EXPECT_OUTPUT "depth images of the 1219 associated pairs are missing.*--skip-missing")
# A real talking-head clip, first 30 frames, decoded and stored as lossless PNG.
headon_convert_e2e(video video ${HEADON_SHARED_DIR}/data/video/short_hamilton_clip.mp4 OPTIONS --max-frames 30
  CHECKS "frames>=30;frames<=30;verified_frames>=30")
# An image folder (Biwi's five RGB PNGs).
headon_convert_e2e(images images ${RGBD}/biwi_seq01/seq01_first5_rgbd/rgb CHECKS "frames>=5;verified_frames>=5")

# Refusals: an output folder that is not a sequence is never replaced; an unknown kind.
file(MAKE_DIRECTORY ${E2E_OUT}/not_a_sequence/keep)
headon_e2e(convert_refuses_foreign_folder EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} convert --from biwi ${RGBD}/biwi_seq01 --out ${E2E_OUT}/not_a_sequence --overwrite
  EXPECT_OUTPUT "not_a_sequence' exists and is not a sequence folder [(]no sequence.json[)]; refusing to replace it")
headon_e2e(convert_unknown_kind EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} convert --from kinect ${RGBD}/biwi_seq01 --out ${SEQUENCES}/unknown
  EXPECT_OUTPUT "unknown --from 'kinect' [(]tum, 7scenes")

# Odometry on the converted 7-Scenes folder equals odometry on the original layout, bit for bit in
# every reported error (ms_per_frame is a timing and differs).
foreach(method point-to-plane hybrid)
  set(common --first 0 --last 99 --method ${method} --json)
  set(command_a ${HEADON_TOOL} odometry --sequence ${SEVEN_SCENES} ${common} ${SEQUENCES}/odometry_original_${method}.json)
  set(command_b ${HEADON_TOOL} odometry --sequence ${SEQUENCES}/7scenes ${common} ${SEQUENCES}/odometry_converted_${method}.json)
  set(keys frames ate_rmse_m unaligned_rmse_m rpe_trans_m rpe_rot_deg)
  # Quoted, each list stays one argument: the script receives it as a list.
  add_test(NAME e2e.odometry_converted_equals_original_${method}
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND_A=${command_a}" -DJSON_A=${SEQUENCES}/odometry_original_${method}.json
                   "-DCOMMAND_B=${command_b}" -DJSON_B=${SEQUENCES}/odometry_converted_${method}.json
                   "-DKEYS=${keys}" -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/compare_json.cmake)
  set_tests_properties(e2e.odometry_converted_equals_original_${method} PROPERTIES
                       FIXTURES_REQUIRED converted_7scenes ENVIRONMENT "HEADON_VALIDATION=1")
endforeach()

# A converted folder whose sequence.json is cut short: odometry names the file and says why.
add_test(NAME e2e.make_truncated_sequence
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${SEQUENCES}/biwi -DOUT=${SEQUENCES}/biwi_truncated
                 -DFILE=sequence.json -DBYTES=300 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/truncate_file.cmake)
set_tests_properties(e2e.make_truncated_sequence PROPERTIES FIXTURES_REQUIRED converted_biwi
                     FIXTURES_SETUP truncated_sequence)
headon_e2e(odometry_truncated_sequence_json EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} odometry --sequence ${SEQUENCES}/biwi_truncated
  EXPECT_OUTPUT "biwi_truncated/sequence.json': truncated JSON [(]the file ends early[)]")
set_tests_properties(e2e.odometry_truncated_sequence_json PROPERTIES FIXTURES_REQUIRED truncated_sequence)
