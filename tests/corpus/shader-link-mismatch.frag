in vec3 vColor;
void main() { sd_colour = vec4(vColor, 1.0); }
