#pragma once
// Parameters of the blendshape transfer (transfer.h). Distances in metres.
#include <cstdint>

namespace headon::transfer {

struct TransferParams {
    // A proxy vertex takes the model's displacements only where the model lies this close (the
    // paper's thres_transfer, §4.3) and the proxy's normal is within the angle of the model
    // triangle's; elsewhere (hair, clothing, the proxy's smoothing in creases) it stays still.
    float max_distance_m = 0.005f;
    float max_normal_angle_deg = 45.0f;
    // The nearest model vertex is searched this far (the grid cell); the closest point on its
    // triangles then decides. Above max_distance_m by the model's longest edges near the face (~4 mm),
    // so a proxy vertex over the middle of a large triangle still finds a corner.
    float search_radius_m = 0.01f;
    // The displacements fade from 0 at the transfer region's border to full strength at this graph
    // distance inside it, along the proxy's edges (smoothstep), so the deformed proxy has no crack.
    float feather_m = 0.01f;
    // Region masks on the model (model_masks.h): the eyes' and the inner lips' landmark outlines in the
    // model's frontal view, grown by these margins (then falling linearly to 0 over another margin).
    float eye_margin_m = 0.003f;
    float mouth_margin_m = 0.004f;
    // Rounds of 1-ring averaging of the eye and mouth masks on the proxy (their feathering).
    int mask_smoothing_rounds = 2;
    // Fewer proxy vertices in the transfer region than this: the fit does not lie on this proxy.
    uint32_t min_region_vertices = 200;
};

}  // namespace headon::transfer
