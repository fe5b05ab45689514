#pragma once
// Pinhole intrinsics in the engine's convention (docs/architecture.md, "Conventions that bite"):
// OpenCV camera axes (x right, y down, z forward, metres) and pixel centres at +0.5, so pixel (i, j)
// back-projects through ((i + 0.5 - cx) / fx, (j + 0.5 - cy) / fy, 1). With that convention halving
// the resolution halves every intrinsic exactly, which keeps pyramid levels consistent without
// half-pixel fudges.
namespace headon {

struct Intrinsics {
    double fx = 0, fy = 0, cx = 0, cy = 0;
    int width = 0, height = 0;

    // Intrinsics of pyramid level `level` (each level halves width and height).
    Intrinsics at_level(int level) const {
        Intrinsics k = *this;
        for (int l = 0; l < level; ++l) {
            k.fx *= 0.5; k.fy *= 0.5; k.cx *= 0.5; k.cy *= 0.5;
            k.width /= 2; k.height /= 2;
        }
        return k;
    }
};

}  // namespace headon
