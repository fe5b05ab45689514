#pragma once
// Parameters of the space-time segmentation (paper §5.1; docs/accuracy.md, "Segmentation"). One set
// for every sequence: the values follow from the sensor and the proxy, not from any one recording
// (why each is what it is, below).
namespace headon::segmentation {

struct SegmentationParams {
    // Trimap from the re-projected proxy M: sure foreground F = M ⊖ disc(erode_px), sure background
    // B = image \ (M ⊕ disc(dilate_px)); between them the uncertain band. The proxy is a TSDF
    // surface of 4 mm voxels tracked to ~2 mm, so its silhouette is within a few pixels of the truth
    // at 0.8 m (1 px ≈ 1.4 mm at f = 570); the hair shell and the grazing silhouette, which depth
    // rarely sees, can be missing from it by more — hence the wider dilation.
    int erode_px = 6;
    int dilate_px = 16;
    // HSV background subtraction in the band: colours compared in the HSV cone
    // (S·V·cos H, S·V·sin H, V), all in [0, 1], so hue counts only where a colour has saturation
    // and brightness; a distance above this is "differs from the empty scene" → probable foreground.
    // The sensor's colour noise is σ ≈ 0.006 per channel (docs/synthetic.md), so 0.08 is > 10 σ.
    double hsv_threshold = 0.08;
    // Depth, where the sample is valid and the background's is too (registered RGB-D): a sample
    // more than this in front of the empty scene is probable foreground, one within it of the
    // background is probable background (also inside the eroded proxy: the proxy may be too wide).
    // The reconstruction's own background margin (reconstruct --background-margin).
    double depth_margin_m = 0.1;
    // Outlier removal on the probable-foreground set (paper: "further erosion and dilation"):
    // a morphological opening then closing with a disc of this radius.
    int cleanup_px = 1;
    // GrabCut's EM iterations per slice (OpenCV's own examples use 1–5; the trimap already holds
    // most of the labels, so a few suffice).
    int grabcut_iterations = 3;
    // The region of interest: the bounding box of every frame's dilated proxy, grown by this.
    // Outside it everything is background and no slice is cut there.
    int roi_margin_px = 8;
    // Run GrabCut on the x- and y-slices of the space-time volume (false: the t-slices alone, i.e.
    // per-frame GrabCut, the comparison figure).
    bool space_time = true;
};

}  // namespace headon::segmentation
