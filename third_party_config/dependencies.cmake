# CMake glue for the Debian packages in debian-packages.txt.
find_package(Vulkan 1.3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio quality calib3d)  # calib3d: solvePnP (RGB-only face tracking start)
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_program(HEADON_GLSLC glslc REQUIRED)
# SPIRV-Cross (libspirv-cross-c-shared-dev ships the static C++ core too): reflection of the
# embedded SPIR-V's bindings, which the frame graph checks dispatches against (spirv-cross-core).
find_package(spirv_cross_core CONFIG REQUIRED)
find_package(TinyGLTF REQUIRED)  # Debian's shared build of tinygltf (TinyGLTF::TinyGLTF)
find_package(OpenMesh REQUIRED)  # OpenMeshCore
find_package(OpenEXR 3 REQUIRED)  # float32 depth in sequence folders (OpenEXR::OpenEXR)
# Capture sources (engine/capture): V4L2 needs only the kernel headers (linux-libc-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBFREENECT REQUIRED IMPORTED_TARGET libfreenect)  # Kinect v1 (fakenect plays it back in tests)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)        # RGB-D sensor discovery, hotplug
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)   # MJPEG frames
pkg_check_modules(OPENNI2 REQUIRED IMPORTED_TARGET libopenni2)       # Asus Xtion / Orbbec
pkg_check_modules(DLIB REQUIRED dlib-1)  # face landmarks (compute/landmarks)
# dlib-1.pc gives BLAS, LAPACK and its image libraries as full paths, which pkg_check_modules files as
# link options (put before the objects, where the linker drops them: "DSO missing"), so link them as libraries.
add_library(headon_dlib INTERFACE)
target_link_libraries(headon_dlib INTERFACE ${pkgcfg_lib_DLIB_dlib} ${DLIB_LDFLAGS_OTHER} Threads::Threads)
find_library(HEADON_OPENNI2_LIBRARY OpenNI2 REQUIRED)  # Debian's libopenni2.pc names /usr/lib, the library is multiarch
set(FAKENECT_LIBRARY_DIR /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/fakenect CACHE PATH "Debian's fakenect playback libfreenect")
set(HEADON_DLIB_SHAPE_PREDICTOR /usr/share/dlib/shape_predictor_68_face_landmarks.dat CACHE FILEPATH
    "dlib's 68-point predictor (libdlib-data); HEADON_LANDMARK_MODEL overrides it at run time")
