// Writes vColour; the fragment stage reads vColor (a link error).
out vec3 vColour;
void main() { vColour = sd_material.kd; }
