// spirv/fallback.glsl: the Phong project rule of SPEC §3. Where the linearly interpolated
// normal is shorter than 1e-6 (near-opposite vertex normals), use the normal of the vertex
// with the largest barycentric weight.
//
// Without VK_KHR_fragment_shader_barycentric (lavapipe has none), the weights are
// recomputed here from the triangle itself: gl_PrimitiveID indexes the index and vertex
// buffers, bound as storage buffers. This branch is taken on a handful of pixels at most,
// so it costs nothing in the common case, unlike passing barycentrics through a
// geometry shader on every triangle.
layout(set = 0, binding = SB_BINDING_INDICES, std430) readonly buffer Indices { uint indices[]; };
layout(set = 0, binding = SB_BINDING_VERTICES, std430) readonly buffer Vertices { float vertices[]; };

vec3 largest_weight_normal() {
    vec2 p = gl_FragCoord.xy;
    vec2 win[3];
    vec3 nrm[3];
    for (int k = 0; k < 3; ++k) {
        uint v = indices[draw.first_index + 3 * gl_PrimitiveID + k] + uint(draw.vertex_offset);
        uint o = v * SB_VERTEX_FLOATS;
        vec4 clip = draw.mvp * vec4(vertices[o], vertices[o + 1], vertices[o + 2], 1.0);
        // The same viewport mapping as the rasterizer (upright, SPEC §1). A vertex behind
        // the eye (w <= 0) gives a meaningless point, but the result stays a unit normal.
        float w = abs(clip.w) > 1e-30 ? clip.w : 1e-30;
        win[k] = vec2((clip.x / w) * 0.5 + 0.5, 0.5 - (clip.y / w) * 0.5) * frame.viewport.xy;
        nrm[k] = normalize(draw.normal * vec3(vertices[o + 3], vertices[o + 4], vertices[o + 5]));
    }
    // Barycentric weights as signed sub-areas; their common scale does not matter.
    float w0 = (win[1].x - p.x) * (win[2].y - p.y) - (win[2].x - p.x) * (win[1].y - p.y);
    float w1 = (win[2].x - p.x) * (win[0].y - p.y) - (win[0].x - p.x) * (win[2].y - p.y);
    float w2 = (win[0].x - p.x) * (win[1].y - p.y) - (win[1].x - p.x) * (win[0].y - p.y);
    float area = w0 + w1 + w2;
    if (area < 0.0) { w0 = -w0; w1 = -w1; w2 = -w2; }
    if (w0 >= w1 && w0 >= w2) return nrm[0];
    return w1 >= w2 ? nrm[1] : nrm[2];
}

// Linear interpolation normalized, with the project rule for near-zero lengths.
vec3 phong_normal(vec3 n) {
    float len = length(n);
    return len >= SB_PHONG_MIN_LENGTH ? n / len : largest_weight_normal();
}
