#version 460
// Second reduction pass and the 6×6 Gauss–Newton step, on the GPU so the iteration loop never
// waits for the CPU: 32 invocations each sum one column of the partials (no barrier inside the
// loop; row 0's HEADON_ICP_ROWS_SLOT says how many rows the reduce wrote), then one invocation
// solves A ξ = −b by Cholesky and updates T ← [Rodrigues(ω) | τ] · T.
// CPU reference: icp::reference::solve / apply_increment.
#include "common/icp_interface.h"
#include "common/so3.glsl"

layout(local_size_x = HEADON_ICP_PARTIAL_STRIDE, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) buffer State { IcpState state; };
layout(std430, binding = 1) readonly buffer Partials { float partials[]; };
layout(push_constant) uniform PushBlock { IcpSolvePush pc; };

shared float sums[HEADON_ICP_PARTIAL_STRIDE];

void main() {
    uint column = gl_LocalInvocationID.x;
    uint rows = min(uint(partials[HEADON_ICP_ROWS_SLOT]), pc.partial_rows);
    float sum = 0.0;
    for (uint row = 0u; row < rows; ++row) sum += partials[row * HEADON_ICP_PARTIAL_STRIDE + column];
    sums[column] = sum;
    barrier();
    if (column != 0u) return;

    float count = sums[28];
    state.inliers = count;
    state.sq_residual = sums[27];
    if (count < float(HEADON_ICP_MIN_INLIERS)) {
        state.rejected_steps += 1u;
        return;
    }
    // Unpack the upper triangle into a full symmetric matrix and factor A = L Lᵀ.
    float A[36];
    uint k = 0u;
    for (uint i = 0u; i < 6u; ++i)
        for (uint j = i; j < 6u; ++j) {
            A[i * 6u + j] = sums[k];
            A[j * 6u + i] = sums[k];
            ++k;
        }
    float max_diagonal = 0.0;
    for (uint i = 0u; i < 6u; ++i) max_diagonal = max(max_diagonal, A[i * 7u]);
    const float pivot_floor = float(HEADON_ICP_PIVOT_FLOOR) * max_diagonal;
    float L[36];
    for (uint i = 0u; i < 36u; ++i) L[i] = 0.0;
    for (uint j = 0u; j < 6u; ++j) {
        float d = A[j * 6u + j];
        for (uint p = 0u; p < j; ++p) d -= L[j * 6u + p] * L[j * 6u + p];
        if (!(d > pivot_floor)) {
            state.rejected_steps += 1u;
            return;
        }
        L[j * 6u + j] = sqrt(d);
        for (uint i = j + 1u; i < 6u; ++i) {
            float s = A[i * 6u + j];
            for (uint p = 0u; p < j; ++p) s -= L[i * 6u + p] * L[j * 6u + p];
            L[i * 6u + j] = s / L[j * 6u + j];
        }
    }
    // Forward (L y = −b) and back (Lᵀ ξ = y) substitution.
    float y[6];
    for (uint i = 0u; i < 6u; ++i) {
        float s = -sums[21u + i];
        for (uint p = 0u; p < i; ++p) s -= L[i * 6u + p] * y[p];
        y[i] = s / L[i * 6u + i];
    }
    float xi[6];
    for (int i = 5; i >= 0; --i) {
        float s = y[i];
        for (int p = i + 1; p < 6; ++p) s -= L[p * 6 + i] * xi[p];
        xi[i] = s / L[i * 6 + i];
    }
    mat4 increment = mat4(rodrigues(vec3(xi[0], xi[1], xi[2])));
    increment[3] = vec4(xi[3], xi[4], xi[5], 1.0);
    state.target_from_source = increment * state.target_from_source;
    state.steps += 1u;
}
