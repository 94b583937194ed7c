#version 300 es
// SPDX-License-Identifier: MIT
// amphibox — glyphs: the atlas holds FreeType's 8-bit coverage per pixel.
precision mediump float;
uniform sampler2D u_atlas;
in vec4 v_color;
in vec2 v_uv;
out vec4 o_color;
void main() {
    o_color = vec4(v_color.rgb, v_color.a * texture(u_atlas, v_uv).r);
}
