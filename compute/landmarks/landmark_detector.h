#pragma once
// The seam between HeadOn and whatever finds faces and fits 68 landmarks. The implementation in
// dlib_landmarks.h uses dlib's HOG face detector and its 68-point ERT predictor, whose model is
// trained on iBUG 300-W under non-commercial terms: nothing outside this folder names dlib, so a
// permissively licensed detector can replace it by implementing this interface.
//
// Two operations, because they differ by two orders of magnitude in cost on a CPU (design §8:
// HOG search 80–210 ms per 640×480 image, a landmark fit 4–5 ms): `detect_faces` searches the
// whole image, `fit` places the 68 points inside a given box. LandmarkTracker (landmark_tracker.h)
// searches once and then fits each frame in the box that follows from the previous frame's points.
#include <string>
#include <vector>

#include "compute/landmarks/face_landmarks.h"

namespace headon::landmarks {

class LandmarkDetector {
public:
    virtual ~LandmarkDetector() = default;
    // For reports and messages, e.g. "dlib HOG + shape_predictor_68_face_landmarks.dat".
    virtual std::string name() const = 0;
    // Every face in the image, the highest score first; empty when there is none.
    virtual std::vector<FaceDetection> detect_faces(const GreyImage& image) = 0;
    // The 68 points of the face framed by `box` (framed as detect_faces frames faces).
    virtual LandmarkPoints fit(const GreyImage& image, const FaceBox& box) = 0;
};

}  // namespace headon::landmarks
