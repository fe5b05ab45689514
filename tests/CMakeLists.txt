find_package(GTest REQUIRED)
include(GoogleTest)

# unit/: no GPU (graph compilation, formats, math, CPU references).
file(GLOB HEADON_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(headon_unit_tests ${HEADON_UNIT_TESTS})
target_link_libraries(headon_unit_tests PRIVATE headon_compute GTest::gtest_main)
target_compile_definitions(headon_unit_tests PRIVATE HEADON_SHARED_DIR="${HEADON_SHARED_DIR}")
# The tool's number options and progress line need nothing but the standard library.
target_sources(headon_unit_tests PRIVATE ${CMAKE_SOURCE_DIR}/apps/headon/args.cpp ${CMAKE_SOURCE_DIR}/apps/headon/progress.cpp)
# FakenectPlayback.* needs fakenect first on the library path: it runs as unit.capture_fakenect_playback
# (tests/e2e/capture.cmake), so it is left out here rather than listed as a disabled test.
gtest_discover_tests(headon_unit_tests TEST_PREFIX "unit." DISCOVERY_TIMEOUT 60 TEST_FILTER "-FakenectPlayback.*")

# gpu/: on whatever Vulkan device is chosen (lavapipe in CI), validation layers on.
file(GLOB HEADON_GPU_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/*.cpp)
if(HEADON_GPU_TESTS)
  add_executable(headon_gpu_tests ${HEADON_GPU_TESTS})
  target_link_libraries(headon_gpu_tests PRIVATE headon_compute GTest::gtest_main)
  target_compile_definitions(headon_gpu_tests PRIVATE HEADON_SHARED_DIR="${HEADON_SHARED_DIR}")
  gtest_discover_tests(headon_gpu_tests TEST_PREFIX "gpu." DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "HEADON_VALIDATION=1")
endif()

# e2e/: the command-line tool on real data against ground truth.
include(${CMAKE_CURRENT_SOURCE_DIR}/e2e/e2e.cmake OPTIONAL)
