#version 300 es
// SPDX-License-Identifier: MIT
// amphibox — the finished frame (RGBA8, image row 0 at texel row 0) turned
// into the bytes of a yuv420p picture, four bytes a fragment, so that reading
// the W/4 x 3H/2 RGBA8 target back gives the three planes one after the
// other: Y (W x H), then Cb and Cr (W/2 x H/2 each; a target row holds two of
// their rows). BT.709, limited (video) range, as the MP4 is tagged: Y = 16 +
// 219 Y', Cb = 128 + 224 (B - Y') / 1.8556, Cr = 128 + 224 (R - Y') / 1.5748,
// chroma from the mean of each 2 x 2 block. W must be a multiple of 8 and H
// of 4.
precision highp float;
precision highp int;
uniform highp sampler2D u_frame;
uniform ivec2 u_size; // W, H of the frame
layout(location = 0) out vec4 o_bytes;

const vec3 KY = vec3(0.2126, 0.7152, 0.0722);

float luma(ivec2 p) { return dot(KY, texelFetch(u_frame, p, 0).rgb); }

// Cb or Cr (plane 0 or 1), in [-0.5, 0.5], of chroma sample c
float chroma(ivec2 c, int plane) {
    ivec2 p = 2 * c;
    vec3 s = texelFetch(u_frame, p, 0).rgb + texelFetch(u_frame, p + ivec2(1, 0), 0).rgb +
             texelFetch(u_frame, p + ivec2(0, 1), 0).rgb + texelFetch(u_frame, p + ivec2(1, 1), 0).rgb;
    s *= 0.25;
    float y = dot(KY, s);
    return plane == 0 ? (s.b - y) / 1.8556 : (s.r - y) / 1.5748;
}

void main() {
    ivec2 t = ivec2(gl_FragCoord.xy);
    int W = u_size.x, H = u_size.y;
    if (t.y < H) {
        int x = 4 * t.x;
        vec4 y = vec4(luma(ivec2(x, t.y)), luma(ivec2(x + 1, t.y)), luma(ivec2(x + 2, t.y)),
                      luma(ivec2(x + 3, t.y)));
        o_bytes = (16.0 + 219.0 * y) / 255.0;
    } else {
        int k = t.y - H, quarter = H / 4;
        int plane = k < quarter ? 0 : 1;
        k -= plane * quarter;
        int w8 = W / 8;
        int row = 2 * k + t.x / w8, x = 4 * (t.x - (t.x / w8) * w8);
        vec4 c = vec4(chroma(ivec2(x, row), plane), chroma(ivec2(x + 1, row), plane),
                      chroma(ivec2(x + 2, row), plane), chroma(ivec2(x + 3, row), plane));
        o_bytes = (128.0 + 224.0 * c) / 255.0;
    }
}
