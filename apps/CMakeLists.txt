file(GLOB HEADON_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/headon/*.cpp)
add_executable(headon ${HEADON_CLI_SOURCES})
# highgui only for the tool's windows (`play --show`); the engine never opens one. photo only for
# `bench --poisson`'s peer (seamlessClone).
find_package(OpenCV 4 REQUIRED COMPONENTS highgui photo)
target_link_libraries(headon PRIVATE headon_compute opencv_highgui opencv_photo)
target_compile_definitions(headon PRIVATE HEADON_SHARED_DIR="${HEADON_SHARED_DIR}"
                           HEADON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
