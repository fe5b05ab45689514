// The Gram matrix's upper triangle as 4×4 blocks (i, j), i ≤ j, numbered row by row: block row i
// holds ROW_VEC4S − i blocks. Shared by facefit/normal_equations and facefit/gram_sum.
#define UPPER_BLOCKS (ROW_VEC4S * (ROW_VEC4S + 1u) / 2u)
uvec2 upper_block(uint b) {
    uint i = 0u, first = 0u;
    while (first + (ROW_VEC4S - i) <= b) {
        first += ROW_VEC4S - i;
        ++i;
    }
    return uvec2(i, i + (b - first));
}
