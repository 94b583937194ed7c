#version 300 es
// SPDX-License-Identifier: MIT
// amphibox — shapes with edge-distance coverage (cheap on llvmpipe, unlike MSAA).
// a_aa.z selects how coverage is found, all distances in pixels:
//   z == 0: polygon: x is the coverage itself, 1 inside, falling to 0 across a
//           1-px feather strip laid along each edge (interpolated per vertex);
//   z  > 0: disc of radius z: xy is the offset from the centre (an SDF);
//   z  < 0: line of half-width -z: x is the signed distance from the centre line.
// u_feather is the width of the disc and line edge ramp: 1 px, or ~0 for hard
// edges (polygons without a strip are hard-edged: x = 1 everywhere).
precision highp float;
uniform float u_feather;
in vec4 v_color;
in vec3 v_aa;
out vec4 o_color;
void main() {
    float cov;
    if (v_aa.z > 0.0)
        cov = clamp((v_aa.z - length(v_aa.xy)) / u_feather + 0.5, 0.0, 1.0);
    else if (v_aa.z < 0.0)
        cov = clamp((-v_aa.z - abs(v_aa.x)) / u_feather + 0.5, 0.0, 1.0);
    else
        cov = clamp(v_aa.x, 0.0, 1.0);
    o_color = vec4(v_color.rgb, v_color.a * cov);
}
