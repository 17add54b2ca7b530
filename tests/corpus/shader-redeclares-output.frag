// Declares the interface's output itself: a clash with shadediff's declaration.
out vec4 sd_colour;
void main() { sd_colour = vec4(1.0); }
