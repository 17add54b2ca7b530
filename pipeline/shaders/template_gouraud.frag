// A correct Gouraud fragment stage for `shadediff validate` (shader
// interface 1, docs/shader-interface.md), with template_gouraud.vert: the
// interpolated colour of the side the viewer sees; on a textured material
// the texel multiplies only the kd part (rest + texel * (full - rest): the
// model is linear in kd).
in vec3 frontColour, backColour;
in vec3 frontRest, backRest;

void main() {
    vec3 full = gl_FrontFacing ? frontColour : backColour;
    vec3 rest = gl_FrontFacing ? frontRest : backRest;
    vec3 texel = sd_has_texture ? texture(sd_texture, sd_uv).rgb : vec3(1.0);
    sd_colour = vec4(rest + texel * (full - rest), 1.0);
}
