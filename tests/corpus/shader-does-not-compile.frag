// A fragment stage with a type error on line 4.
void main() {
    vec3 n = normalize(sd_normal);
    float x = n;
    sd_colour = vec4(x, x, x, 1.0);
}
