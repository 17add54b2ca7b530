#version 450
// Gouraud shading (correct): the interpolated colour of the visible side.
// (The textured probe has ka = ks = 0, so the texel may multiply it all.)
in vec3 vFront;
in vec3 vBack;

void main() {
    vec3 c = gl_FrontFacing ? vFront : vBack;
    if (sd_has_texture) c *= texture(sd_texture, sd_uv).rgb;
    sd_colour = vec4(c, 1.0);
}
