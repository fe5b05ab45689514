#pragma once
// dlib's frontal face detector (HOG features, a linear SVM over an image pyramid) and its 68-point
// ensemble-of-regression-trees predictor (Kazemi & Sullivan 2014) behind LandmarkDetector.
//
// Licence: the model file (Debian libdlib-data) is trained on iBUG 300-W, whose terms allow
// non-commercial use only. dlib itself is Boost-licensed. Keep callers on LandmarkDetector so the
// model can be swapped for a permissively licensed one.
//
// Only dlib_landmarks.cpp includes dlib's headers (they take long to compile).
#include <filesystem>
#include <memory>

#include "compute/landmarks/landmark_detector.h"
#include "engine/util/result.h"

namespace headon::landmarks {

struct DlibDetectorOptions {
    // Empty: $HEADON_LANDMARK_MODEL if set, else the path libdlib-data installs
    // (/usr/share/dlib/shape_predictor_68_face_landmarks.dat).
    std::filesystem::path model_path;
    // Times the image is doubled before the HOG search. dlib's detector window is 80×80 pixels, so
    // 0 finds faces of about 80 px and larger; each doubling halves that and quadruples the cost.
    int upsample = 0;
};

// The model path the options resolve to.
std::filesystem::path dlib_model_path(const DlibDetectorOptions& options);

// Errors name the model file: missing, not a regular file, or not a dlib shape predictor
// (corrupt, truncated, another kind of model), or a predictor without 68 points.
Result<std::unique_ptr<LandmarkDetector>> make_dlib_detector(const DlibDetectorOptions& options = {});

}  // namespace headon::landmarks
