// The one file that includes dlib (see dlib_landmarks.h).
#include "compute/landmarks/dlib_landmarks.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/image_transforms.h>

#include "engine/util/quoted.h"

#ifndef HEADON_DLIB_SHAPE_PREDICTOR
#define HEADON_DLIB_SHAPE_PREDICTOR "/usr/share/dlib/shape_predictor_68_face_landmarks.dat"
#endif

namespace headon::landmarks {
namespace {

// dlib puts pixel centres on integers and its rectangles include their right and bottom pixels;
// the engine puts centres at +0.5 and boxes exclude x1, y1.
glm::dvec2 from_dlib(const dlib::point& p) { return {double(p.x()) + 0.5, double(p.y()) + 0.5}; }
// The predictor takes an integer rectangle, so a box is rounded to the nearest pixel edge.
dlib::rectangle to_dlib(const FaceBox& box) {
    return {long(std::lround(box.x0)), long(std::lround(box.y0)), long(std::lround(box.x1)) - 1,
            long(std::lround(box.y1)) - 1};
}

dlib::array2d<unsigned char> to_dlib(const GreyImage& image) {
    dlib::array2d<unsigned char> out(image.height, image.width);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) out[y][x] = image.at(x, y);
    return out;
}

class DlibDetector final : public LandmarkDetector {
public:
    DlibDetector(dlib::shape_predictor predictor, std::filesystem::path model, int upsample)
        : m_predictor(std::move(predictor)), m_model(std::move(model)), m_upsample(upsample),
          m_detector(dlib::get_frontal_face_detector()) {}

    std::string name() const override { return "dlib HOG + " + m_model.filename().string(); }

    std::vector<FaceDetection> detect_faces(const GreyImage& image) override {
        dlib::array2d<unsigned char> img = to_dlib(image);
        for (int i = 0; i < m_upsample; ++i) dlib::pyramid_up(img);
        std::vector<dlib::rect_detection> found;
        m_detector(img, found);
        std::vector<FaceDetection> faces;
        const dlib::pyramid_down<2> pyramid;  // what pyramid_up inverts
        for (const dlib::rect_detection& d : found)
        {
            const dlib::drectangle r =
                m_upsample ? pyramid.rect_down(dlib::drectangle(d.rect), unsigned(m_upsample)) : dlib::drectangle(d.rect);
            faces.push_back({{r.left(), r.top(), r.right() + 1, r.bottom() + 1}, d.detection_confidence});
        }
        std::sort(faces.begin(), faces.end(), [](const auto& a, const auto& b) { return a.score > b.score; });
        return faces;
    }

    LandmarkPoints fit(const GreyImage& image, const FaceBox& box) override {
        const dlib::array2d<unsigned char> img = to_dlib(image);
        const dlib::full_object_detection shape = m_predictor(img, to_dlib(box));
        LandmarkPoints points;
        for (int i = 0; i < kLandmarkCount; ++i) points[size_t(i)] = from_dlib(shape.part(unsigned(i)));
        return points;
    }

private:
    dlib::shape_predictor m_predictor;
    std::filesystem::path m_model;
    int m_upsample;
    dlib::frontal_face_detector m_detector;
};

}  // namespace

std::filesystem::path dlib_model_path(const DlibDetectorOptions& options) {
    if (!options.model_path.empty()) return options.model_path;
    if (const char* env = std::getenv("HEADON_LANDMARK_MODEL"); env && *env) return env;
    return HEADON_DLIB_SHAPE_PREDICTOR;
}

Result<std::unique_ptr<LandmarkDetector>> make_dlib_detector(const DlibDetectorOptions& options) {
    const std::filesystem::path path = dlib_model_path(options);
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        return make_error("landmark model " + quoted(path) +
                          " does not exist (Debian: apt-get install libdlib-data, or set HEADON_LANDMARK_MODEL)");
    if (!std::filesystem::is_regular_file(path, ec))
        return make_error("landmark model " + quoted(path) + " is not a regular file");
    if (options.upsample < 0 || options.upsample > 3)
        return make_error("landmark detector upsample " + std::to_string(options.upsample) + " is outside 0…3");
    dlib::shape_predictor predictor;
    try {
        std::ifstream in(path, std::ios::binary);
        if (!in) return make_error("cannot open landmark model " + quoted(path));
        dlib::deserialize(predictor, in);
    } catch (const std::exception& e) {
        // dlib::serialization_error for a truncated or foreign file; bad_alloc for a garbage size field.
        return make_error("landmark model " + quoted(path) + " is not a dlib shape predictor: " + e.what());
    }
    if (predictor.num_parts() != unsigned(kLandmarkCount))
        return make_error("landmark model " + quoted(path) + " predicts " + std::to_string(predictor.num_parts()) +
                          " points, expected 68 (iBUG order)");
    return std::unique_ptr<LandmarkDetector>(
        std::make_unique<DlibDetector>(std::move(predictor), path, options.upsample));
}

}  // namespace headon::landmarks
