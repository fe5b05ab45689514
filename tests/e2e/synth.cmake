# `headon synth` (compute/synth, docs/synthetic.md): a short sequence of each scenario as a user
# writes it (validation on: any message fails), and bad input. Included from e2e.cmake.
set(SYNTH_OUT ${E2E_OUT}/synth)
file(MAKE_DIRECTORY ${SYNTH_OUT})
set(SYNTH_MODEL --face-model ${E2E_OUT}/face_model.glb)

foreach(scenario body-calibration eye-calibration performance background)
  headon_e2e(synth_${scenario}
    COMMAND ${HEADON_TOOL} synth --actor 11 --scenario ${scenario} --frames 3 --out ${SYNTH_OUT}/${scenario}
            --overwrite ${SYNTH_MODEL} --json ${SYNTH_OUT}/${scenario}.json --contact-sheet ${SYNTH_OUT}/${scenario}.png
    JSON ${SYNTH_OUT}/${scenario}.json CHECKS "frames>=3;frames<=3;validation_messages<=0")
  set_tests_properties(e2e.synth_${scenario} PROPERTIES FIXTURES_REQUIRED face_model)
endforeach()
# The Kinect preset and every frame's mesh.
headon_e2e(synth_kinect_meshes
  COMMAND ${HEADON_TOOL} synth --actor 12 --scenario performance --frames 2 --sensor kinect --meshes all
          --out ${SYNTH_OUT}/kinect --overwrite ${SYNTH_MODEL} --json ${SYNTH_OUT}/kinect.json
  JSON ${SYNTH_OUT}/kinect.json CHECKS "frames>=2;validation_messages<=0")
set_tests_properties(e2e.synth_kinect_meshes PROPERTIES FIXTURES_REQUIRED face_model)

# Bad input: a clear message saying why, exit status 2 (a bad option) or 1 (a path it cannot use), nothing written.
headon_e2e(synth_unknown_scenario EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} synth --actor 1 --scenario dance --out ${SYNTH_OUT}/never
  EXPECT_OUTPUT "unknown --scenario 'dance' [(]body-calibration")
headon_e2e(synth_negative_seed EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} synth --actor -5 --scenario performance --out ${SYNTH_OUT}/never
  EXPECT_OUTPUT "--actor '-5' is out of range; expected an integer in 0 .. 18446744073709551615")
headon_e2e(synth_huge_seed EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} synth --actor 99999999999999999999999 --scenario performance --out ${SYNTH_OUT}/never
  EXPECT_OUTPUT "--actor '99999999999999999999999' is out of range")
headon_e2e(synth_zero_frames EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} synth --actor 1 --scenario performance --frames 0 --out ${SYNTH_OUT}/never
  EXPECT_OUTPUT "--frames '0' is out of range; expected an integer in 1 .. 100000")
headon_e2e(synth_absurd_frames EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} synth --actor 1 --scenario performance --frames 1000000000 --out ${SYNTH_OUT}/never
  EXPECT_OUTPUT "--frames '1000000000' is out of range")
headon_e2e(synth_bad_fps EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} synth --actor 1 --scenario performance --fps -3 --out ${SYNTH_OUT}/never
  EXPECT_OUTPUT "--fps '-3' is out of range; expected a number in .0, 240. frames/s")
headon_e2e(synth_unknown_sensor EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} synth --actor 1 --scenario performance --sensor webcam --out ${SYNTH_OUT}/never
  EXPECT_OUTPUT "unknown --sensor 'webcam' [(]xtion, kinect[)]")
headon_e2e(synth_unwritable_out EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} synth --actor 1 --scenario performance --frames 1 --out /proc/headon-synth-e2e ${SYNTH_MODEL}
  EXPECT_OUTPUT "cannot create '/proc/[^']*': No such file or directory")
file(WRITE ${SYNTH_OUT}/not_a_sequence/keep.txt "a folder that is not a sequence: --overwrite must not replace it\n")
headon_e2e(synth_out_is_not_a_sequence EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} synth --actor 1 --scenario performance --frames 1 --out ${SYNTH_OUT}/not_a_sequence --overwrite
          ${SYNTH_MODEL}
  EXPECT_OUTPUT "not_a_sequence' exists and is not a sequence folder [(]no sequence.json[)]; refusing to replace it")
headon_e2e(synth_missing_face_model EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} synth --actor 1 --scenario performance --frames 1 --out ${SYNTH_OUT}/never
          --face-model ${SYNTH_OUT}/no_such_model.glb
  EXPECT_OUTPUT "glTF file '[^']*/no_such_model.glb' does not exist")
set_tests_properties(e2e.synth_unwritable_out e2e.synth_out_is_not_a_sequence PROPERTIES FIXTURES_REQUIRED face_model)
