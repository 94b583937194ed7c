#version 300 es
// SPDX-License-Identifier: MIT
// amphibox — shapes: positions in framebuffer pixels (y down, row 0 first in
// the read-back), a colour, and the anti-aliasing attribute a_aa (see shape.frag).
uniform vec2 u_px_to_ndc; // (2 / width, 2 / height)
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_color;
layout(location = 2) in vec3 a_aa;
out vec4 v_color;
out vec3 v_aa;
void main() {
    v_color = a_color;
    v_aa = a_aa;
    gl_Position = vec4(a_pos * u_px_to_ndc - 1.0, 0.0, 1.0);
}
