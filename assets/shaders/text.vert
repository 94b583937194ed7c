#version 300 es
// SPDX-License-Identifier: MIT
// amphibox — glyph quads: positions in framebuffer pixels, atlas coordinates.
uniform vec2 u_px_to_ndc; // (2 / width, 2 / height)
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_color;
layout(location = 2) in vec2 a_uv;
out vec4 v_color;
out vec2 v_uv;
void main() {
    v_color = a_color;
    v_uv = a_uv;
    gl_Position = vec4(a_pos * u_px_to_ndc - 1.0, 0.0, 1.0);
}
