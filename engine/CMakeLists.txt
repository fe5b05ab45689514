# engine/: no algorithm, only the machinery (GPU, frame graph, I/O, utilities).
file(GLOB_RECURSE HEADON_ENGINE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/gpu/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/graph/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/util/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/capture/*.cpp)
add_library(headon_engine STATIC ${HEADON_ENGINE_SOURCES})
target_include_directories(headon_engine PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/glsl)
target_link_libraries(headon_engine PUBLIC Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json
                      ${OpenCV_LIBS} Threads::Threads TinyGLTF::TinyGLTF)
target_link_libraries(headon_engine PRIVATE OpenMeshCore)
target_link_libraries(headon_engine PRIVATE spirv-cross-core)  # engine/gpu/shader_interface.cpp
target_link_libraries(headon_engine PUBLIC OpenEXR::OpenEXR)  # sequence depth (EXR); tests write odd EXRs
target_compile_definitions(headon_engine PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_ENABLE_EXPERIMENTAL)
# Capture (engine/capture): libfreenect, libusb, TurboJPEG, OpenNI2.
target_link_libraries(headon_engine PRIVATE PkgConfig::LIBFREENECT PkgConfig::LIBUSB PkgConfig::TURBOJPEG
                      ${HEADON_OPENNI2_LIBRARY})
target_include_directories(headon_engine PRIVATE ${OPENNI2_INCLUDE_DIRS})
