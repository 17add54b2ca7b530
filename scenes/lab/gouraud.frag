#version 330 core
// The lab's Gouraud fragment stage: the side facing the eye, the diffuse
// part times the texture.
in vec3 FrontDiffuse, FrontRest, BackDiffuse, BackRest;
in vec2 TexCoords;
out vec4 FragColor;

uniform sampler2D diffuseMap;
uniform bool hasDiffuseMap;

void main()
{
    vec3 texel = hasDiffuseMap ? texture(diffuseMap, TexCoords).rgb : vec3(1.0);
    vec3 colour = gl_FrontFacing ? FrontRest + texel * FrontDiffuse : BackRest + texel * BackDiffuse;
    FragColor = vec4(colour, 1.0);
}
