// The body of facefit/solve.comp and facetrack/solve.comp, for rows of ROW_VEC4S vec4s and UNKNOWNS
// unknowns (the includer defines both; see facefit/solve.comp's header).
#include "common/facefit_interface.h"
#include "common/so3.glsl"

#define LANES 128u
#define N UNKNOWNS
#define COLUMNS (4u * ROW_VEC4S)
layout(local_size_x = 128, local_size_y = 1, local_size_z = 1) in;

layout(std430, binding = 0) coherent buffer State { FaceFitState state; };
layout(std430, binding = 1) readonly buffer Gram { float gram[]; };  // facefit/gram_sum.comp
layout(std430, binding = 2) coherent buffer AcceptedGram { float accepted_gram[]; };
layout(std430, binding = 3) coherent buffer Scratch { float A[]; };  // N×N, then the right-hand side
layout(std430, binding = 4) coherent buffer Coefficients { float coefficients[]; };  // the candidate's
layout(push_constant) uniform PushBlock { FitSolvePush pc; };

shared bool accept_step;
shared bool solve_failed;

uint column_of(uint u) { return u < 6u ? u : u + 2u; }  // skips the residual and padding columns
float target_weight(uint t) {
    if (t < pc.identity_count) return pc.identity_weight;
    if (t < pc.identity_count + pc.expression_count) return pc.expression_weight;
    return 0.0;
}
// Unknown u ≥ 6 is target pc.first_target + u − 6 (the rows' window of targets).
float regulariser(uint u) { return u < 6u ? 0.0 : target_weight(pc.first_target + u - 6u); }
// Unused slots and frozen targets get a unit diagonal and no right-hand side: a zero step.
bool unused(uint u) {
    if (u < 6u) return false;
    const uint t = pc.first_target + u - 6u;
    return t >= pc.identity_count + pc.expression_count || t < pc.frozen_targets;
}
float G(uint r, uint c) { return accepted_gram[r * COLUMNS + c]; }

void sync() {
    memoryBarrierBuffer();
    barrier();
}

void main() {
    const uint lane = gl_LocalInvocationID.x;
    const uint targets = pc.identity_count + pc.expression_count;
    if (lane == 0u) {
        float energy = gram[HEADON_FIT_RESIDUAL_COLUMN * COLUMNS + HEADON_FIT_RESIDUAL_COLUMN];
        for (uint t = 0u; t < targets; ++t) energy += target_weight(t) * coefficients[t] * coefficients[t];
        state.candidate_energy = energy;
        state.iterations += 1u;
        accept_step = pc.first_iteration != 0u || energy < state.accepted_energy;
        if (pc.first_iteration != 0u) {
            state.lambda = pc.lambda_initial;
        } else if (accept_step) {
            state.lambda = max(state.lambda * 0.5, 1e-6);
            state.accepted_steps += 1u;
        } else {
            state.lambda = min(state.lambda * 4.0, 1e8);
            state.rejected_steps += 1u;
        }
        if (accept_step) {
            state.accepted_energy = energy;
            state.accepted_pose = state.candidate_pose;
        }
    }
    barrier();
    if (accept_step) {
        for (uint i = lane; i < COLUMNS * COLUMNS; i += LANES) accepted_gram[i] = gram[i];
        for (uint t = lane; t < HEADON_FACE_MAX_TARGETS; t += LANES) state.accepted[t] = coefficients[t];
    }
    sync();
    // The end of a stage: the next stage starts by evaluating the best parameters under its rules.
    if (pc.last_iteration != 0u) {
        for (uint t = lane; t < HEADON_FACE_MAX_TARGETS; t += LANES) coefficients[t] = state.accepted[t];
        if (lane == 0u) state.candidate_pose = state.accepted_pose;
        return;
    }

    // The scaled system: S = D^-1/2 (A + λ diag A) D^-1/2 with unit-diagonal rows for unused slots.
    const float lambda = state.lambda;
    for (uint e = lane; e < N * N; e += LANES) {
        const uint u = e / N, v = e % N;
        float value;
        if (unused(u) || unused(v)) {
            value = u == v ? 1.0 : 0.0;
        } else {
            const float du = G(column_of(u), column_of(u)) + regulariser(u);
            const float dv = G(column_of(v), column_of(v)) + regulariser(v);
            value = G(column_of(u), column_of(v)) / sqrt(max(du, 1e-30) * max(dv, 1e-30));
            if (u == v) value = 1.0 + lambda;  // the scaled diagonal of A, plus Marquardt's λ·diag
        }
        A[e] = value;
    }
    for (uint u = lane; u < N; u += LANES) {
        float rhs = 0.0;
        if (!unused(u)) {
            const float du = G(column_of(u), column_of(u)) + regulariser(u);
            const float c = u < 6u ? 0.0 : state.accepted[pc.first_target + u - 6u];
            const float b = G(column_of(u), HEADON_FIT_RESIDUAL_COLUMN) + regulariser(u) * c;
            rhs = -b / sqrt(max(du, 1e-30));
        }
        A[N * N + u] = rhs;
    }
    if (lane == 0u) solve_failed = false;
    sync();

    // Right-looking Cholesky, A = L Lᵀ in the lower triangle.
    for (uint j = 0u; j < N; ++j) {
        if (lane == 0u) {
            const float d = A[j * N + j];
            if (!(d > float(HEADON_FIT_PIVOT_FLOOR))) solve_failed = true;
            A[j * N + j] = sqrt(max(d, float(HEADON_FIT_PIVOT_FLOOR)));
        }
        sync();
        const float pivot = A[j * N + j];
        for (uint i = j + 1u + lane; i < N; i += LANES) A[i * N + j] /= pivot;
        sync();
        for (uint i = j + 1u + lane; i < N; i += LANES) {
            const float lij = A[i * N + j];
            for (uint k = j + 1u; k <= i; ++k) A[i * N + k] -= lij * A[k * N + j];
        }
        sync();
    }
    if (lane != 0u) return;

    const mat4 accepted_pose = state.accepted_pose;
    if (solve_failed) {
        state.failed_solves += 1u;
        state.lambda = min(state.lambda * 4.0, 1e8);
        state.candidate_pose = accepted_pose;
        for (uint t = 0u; t < HEADON_FACE_MAX_TARGETS; ++t) coefficients[t] = state.accepted[t];
        return;
    }
    // Forward (L y = rhs) in place, then back (Lᵀ x = y).
    for (uint i = 0u; i < N; ++i) {
        float s = A[N * N + i];
        for (uint p = 0u; p < i; ++p) s -= A[i * N + p] * A[N * N + p];
        A[N * N + i] = s / A[i * N + i];
    }
    for (int i = int(N) - 1; i >= 0; --i) {
        float s = A[N * N + uint(i)];
        for (uint p = uint(i) + 1u; p < N; ++p) s -= A[p * N + uint(i)] * A[N * N + p];
        A[N * N + uint(i)] = s / A[uint(i) * N + uint(i)];
    }
    float x[6];
    for (uint u = 0u; u < 6u; ++u) {
        const float du = G(column_of(u), column_of(u));
        x[u] = A[N * N + u] / sqrt(max(du, 1e-30));
    }
    mat4 pose = mat4(rodrigues(vec3(x[0], x[1], x[2])) * mat3(accepted_pose));
    pose[3] = vec4(accepted_pose[3].xyz + vec3(x[3], x[4], x[5]), 1.0);
    state.candidate_pose = pose;
    // Targets outside the rows' window or frozen keep their accepted values.
    for (uint t = 0u; t < HEADON_FACE_MAX_TARGETS; ++t) {
        float value = t < targets ? state.accepted[t] : 0.0;
        const uint u = 6u + t - pc.first_target;
        if (t >= pc.first_target && u < N && !unused(u)) {
            const float du = G(column_of(u), column_of(u)) + regulariser(u);
            value += A[N * N + u] / sqrt(max(du, 1e-30));
            if (t >= pc.identity_count) value = clamp(value, 0.0, 1.0);
        }
        coefficients[t] = value;
    }
}
