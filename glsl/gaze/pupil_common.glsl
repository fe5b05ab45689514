// Shared by the pupil passes and mirrored by compute/gaze/gaze_reference.cpp.

// BT.601 luma of an RGBA8 word, 0..1 (the grey every landmark input uses, unrounded).
float luma_of(uint word) {
    const vec3 c = vec3(float(word & 0xFFu), float((word >> 8) & 0xFFu), float((word >> 16) & 0xFFu));
    return dot(c, vec3(0.299, 0.587, 0.114)) / 255.0;
}

// Even-odd crossing test against the lid polygon (six points in order around the eye).
bool inside_lids(const vec2 lid[6], vec2 p) {
    bool inside = false;
    for (int a = 0, b = 5; a < 6; b = a++) {
        if ((lid[a].y > p.y) != (lid[b].y > p.y)) {
            const float x = lid[b].x + (p.y - lid[b].y) * (lid[a].x - lid[b].x) / (lid[a].y - lid[b].y);
            if (p.x < x) inside = !inside;
        }
    }
    return inside;
}
