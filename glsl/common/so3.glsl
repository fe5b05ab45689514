// The exponential map of so(3): the rotation by |w| about w / |w| (Rodrigues' formula), for the
// Gauss–Newton and Levenberg–Marquardt pose updates (icp/solve.comp, facefit/solve.comp).
// CPU reference: icp::reference::apply_increment.
#ifndef HEADON_SO3_GLSL
#define HEADON_SO3_GLSL

mat3 rodrigues(vec3 w) {
    float theta = length(w);
    if (theta < 1e-12) return mat3(1.0);
    vec3 k = w / theta;
    mat3 K = mat3(0.0, k.z, -k.y, -k.z, 0.0, k.x, k.y, -k.x, 0.0);  // column-major [k]×
    return mat3(1.0) + sin(theta) * K + (1.0 - cos(theta)) * (K * K);
}

#endif
