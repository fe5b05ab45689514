# Capture (docs/capture.md): the Kinect source through the real libfreenect API against Debian's
# fakenect playback library on real 7-Scenes Kinect frames, recording and playing sequences,
# record → play bit-exact for depth, and bad input. Included from e2e.cmake (uses headon_e2e).
set(CAPTURE_OUT ${E2E_OUT}/capture)
file(MAKE_DIRECTORY ${CAPTURE_OUT})
set(FAKENECT_ENV "LD_LIBRARY_PATH=${FAKENECT_LIBRARY_DIR}" "FAKENECT_PATH=${CAPTURE_OUT}/fakenect_dump")

# The unit test that needs fakenect first on the library path (DISABLED_ in the discovered set).
add_test(NAME unit.capture_fakenect_playback
         COMMAND $<TARGET_FILE:headon_unit_tests> --gtest_also_run_disabled_tests --gtest_filter=FakenectPlayback.*)
set_tests_properties(unit.capture_fakenect_playback PROPERTIES ENVIRONMENT "LD_LIBRARY_PATH=${FAKENECT_LIBRARY_DIR}")

# Our dump tool writes a fakenect recording of 10 real Kinect frames; the Kinect source records
# it through libfreenect. The recording's end looks like the device going away: a clear message,
# exit 1, and the 10 frames recorded are kept as a valid sequence that `headon play` reads.
add_test(NAME e2e.capture_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${CAPTURE_OUT}/fakenect_dump ${CAPTURE_OUT}/kinect
                                        ${CAPTURE_OUT}/roundtrip)
set_tests_properties(e2e.capture_clean PROPERTIES FIXTURES_SETUP capture_clean)
headon_e2e(capture_fakenect_dump
  COMMAND ${HEADON_TOOL} fakenect-dump --from ${SEVEN_SCENES} --out ${CAPTURE_OUT}/fakenect_dump --frames 10
  EXPECT_OUTPUT "wrote 10 Kinect frames")
set_tests_properties(e2e.capture_fakenect_dump PROPERTIES FIXTURES_REQUIRED capture_clean FIXTURES_SETUP fakenect_dump)
headon_e2e(record_kinect_device_lost EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} record --source kinect:0 --out ${CAPTURE_OUT}/kinect --frames 100 --reconnect-attempts 1
  EXPECT_OUTPUT "kinect:0: device disconnected.*the 10 frames recorded before are kept")
set_tests_properties(e2e.record_kinect_device_lost PROPERTIES FIXTURES_REQUIRED fakenect_dump FIXTURES_SETUP kinect_recording
                     ENVIRONMENT "${FAKENECT_ENV}")
headon_e2e(play_kinect_recording
  COMMAND ${HEADON_TOOL} play ${CAPTURE_OUT}/kinect --json ${CAPTURE_OUT}/kinect_play.json
  JSON ${CAPTURE_OUT}/kinect_play.json CHECKS "frames>=10;frames<=10;dropped<=0;unpaired<=0")
set_tests_properties(e2e.play_kinect_recording PROPERTIES FIXTURES_REQUIRED kinect_recording)

# Record from a file source, then play the recording against the original: depth, colour and
# timestamps bit-exact.
headon_e2e(record_file
  COMMAND ${HEADON_TOOL} record --source file:${SEVEN_SCENES}?pace=fast --frames 30 --out ${CAPTURE_OUT}/roundtrip
          --json ${CAPTURE_OUT}/roundtrip_record.json
  JSON ${CAPTURE_OUT}/roundtrip_record.json CHECKS "frames>=30;frames<=30;dropped<=0;unpaired<=0")
set_tests_properties(e2e.record_file PROPERTIES FIXTURES_REQUIRED capture_clean FIXTURES_SETUP capture_roundtrip)
headon_e2e(play_roundtrip_bit_exact
  COMMAND ${HEADON_TOOL} play ${CAPTURE_OUT}/roundtrip --compare ${SEVEN_SCENES} --json ${CAPTURE_OUT}/roundtrip_play.json
  JSON ${CAPTURE_OUT}/roundtrip_play.json
  CHECKS "compared_frames>=30;mismatches<=0;depth_mismatches<=0;rate_hz>=29.99;rate_hz<=30.01;missing_frames<=0")
set_tests_properties(e2e.play_roundtrip_bit_exact PROPERTIES FIXTURES_REQUIRED capture_roundtrip)
add_test(NAME e2e.capture_truncate_sequence
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${CAPTURE_OUT}/roundtrip -DOUT=${CAPTURE_OUT}/truncated
                 -DFILE=sequence.json -DBYTES=200 -P ${CMAKE_CURRENT_SOURCE_DIR}/e2e/truncate_file.cmake)
set_tests_properties(e2e.capture_truncate_sequence PROPERTIES FIXTURES_REQUIRED capture_roundtrip FIXTURES_SETUP capture_truncated)
headon_e2e(play_truncated_sequence EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} play ${CAPTURE_OUT}/truncated EXPECT_OUTPUT "truncated/sequence.json': truncated JSON [(]the file ends early[)]")
set_tests_properties(e2e.play_truncated_sequence PROPERTIES FIXTURES_REQUIRED capture_truncated)

# Bad input: each a clear message naming the device or value and why, and its exit status.
headon_e2e(record_missing_v4l2 EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} record --source v4l2:/dev/video0 --out ${CAPTURE_OUT}/none EXPECT_OUTPUT "v4l2:/dev/video0: cannot open: No such file or directory")
headon_e2e(record_unsupported_format EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} record --source v4l2:/dev/video0?format=h264 --out ${CAPTURE_OUT}/none
  EXPECT_OUTPUT "unsupported pixel format 'h264' [(]yuyv, mjpeg")
headon_e2e(record_openni_missing EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} record --source openni:0 --out ${CAPTURE_OUT}/none EXPECT_OUTPUT "openni:0: no OpenNI2 device 0 [(]OpenNI2 enumerates 0 device")
headon_e2e(record_absurd_frames EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} record --source file:${SEVEN_SCENES} --out ${CAPTURE_OUT}/none --frames 0
  EXPECT_OUTPUT "--frames '0' is out of range; expected an integer in 1 .. 100000000")
headon_e2e(record_absurd_fps EXPECT_FAIL 1
  COMMAND ${HEADON_TOOL} record --source v4l2:/dev/video0?fps=100000 --out ${CAPTURE_OUT}/none EXPECT_OUTPUT "option fps=100000 is not an integer in .1, 1000.")
headon_e2e(record_unknown_kind EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} record --source webcam:0 --out ${CAPTURE_OUT}/none EXPECT_OUTPUT "source 'webcam:0': unknown kind 'webcam' [(]v4l2, kinect")
headon_e2e(devices_lists_capture
  COMMAND ${HEADON_TOOL} devices EXPECT_OUTPUT "cameras and sensors:.*searched V4L2.*searched OpenNI2")

# `play --show` under Xvfb (a real X server without a screen): every frame drawn in a window; and
# without a display, a clear refusal rather than a crash in the GUI toolkit.
find_program(XVFB_RUN xvfb-run REQUIRED)
headon_e2e(play_show_window
  COMMAND ${XVFB_RUN} -a ${HEADON_TOOL} play ${CAPTURE_OUT}/roundtrip --show EXPECT_OUTPUT "shown in a window: 30 frames")
set_tests_properties(e2e.play_show_window PROPERTIES FIXTURES_REQUIRED capture_roundtrip)
headon_e2e(play_show_without_display EXPECT_FAIL 2
  COMMAND ${HEADON_TOOL} play ${CAPTURE_OUT}/roundtrip --show EXPECT_OUTPUT "--show needs a display [(]neither DISPLAY nor WAYLAND_DISPLAY is set")
set_tests_properties(e2e.play_show_without_display PROPERTIES FIXTURES_REQUIRED capture_roundtrip
                     ENVIRONMENT "DISPLAY=;WAYLAND_DISPLAY=")
