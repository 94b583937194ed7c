#version 300 es
// SPDX-License-Identifier: MIT
// amphibox — one triangle that covers the whole target, made from the vertex
// number alone (no attributes): the RGB to YUV pass (yuv.frag).
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1));
    gl_Position = vec4(p, 0.0, 1.0);
}
