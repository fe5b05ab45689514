# compute/<stage>/: each stage's passes, parameters and CPU reference. Depends only on engine/.
file(GLOB_RECURSE HEADON_COMPUTE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(headon_compute STATIC ${HEADON_COMPUTE_SOURCES})
target_link_libraries(headon_compute PUBLIC headon_engine headon_shaders)
target_link_libraries(headon_compute PRIVATE OpenMeshCore)  # compute/mesh cleanup
# Only compute/landmarks/dlib_landmarks.cpp includes dlib (its headers compile slowly).
target_link_libraries(headon_compute PRIVATE headon_dlib)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/landmarks/dlib_landmarks.cpp PROPERTIES
    COMPILE_DEFINITIONS HEADON_DLIB_SHAPE_PREDICTOR="${HEADON_DLIB_SHAPE_PREDICTOR}")
