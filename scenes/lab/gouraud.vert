#version 330 core
// The lab's Gouraud version: the same model lit per vertex (world space),
// for the front and the back of the surface; the diffuse part is kept apart
// so that the fragment stage can multiply it by the texture.
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aNormal;
layout (location = 2) in vec2 aTexCoords;

out vec3 FrontDiffuse, FrontRest, BackDiffuse, BackRest;
out vec2 TexCoords;

struct Material {
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    float shininess;
};

struct PointLight {
    vec3 position;
    float constant;
    float linear;
    float quadratic;
    vec3 diffuse;
    vec3 specular;
};

#define NR_POINT_LIGHTS 4

uniform mat4 model;
uniform mat4 view;
uniform mat4 projection;
uniform mat3 normalMatrix;
uniform vec3 viewPos;
uniform vec3 ambientLight;
uniform Material material;
uniform vec3 dirLightDirection;
uniform vec3 dirLightColour;
uniform int numPointLights;
uniform PointLight pointLights[NR_POINT_LIGHTS];

float safePow(float x, float e)
{
    if (e <= 0.0) return 1.0;
    if (x <= 0.0) return 0.0;
    return pow(min(x, 1.0), e);
}

// Adds one light's diffuse and specular parts (times a) for the unit L.
void addLight(vec3 N, vec3 V, vec3 L, float a, vec3 diffuse, vec3 specular,
              inout vec3 outDiffuse, inout vec3 outRest)
{
    float nl = dot(N, L);
    if (nl <= 0.0 || a <= 0.0) return;
    outDiffuse += a * material.diffuse * diffuse * nl;
    vec3 H = L + V;
    if (length(H) > 1e-20)
        outRest += a * material.specular * specular *
                   safePow(max(dot(N, normalize(H)), 0.0), material.shininess);
}

void shade(vec3 P, vec3 N, vec3 V, out vec3 outDiffuse, out vec3 outRest)
{
    outDiffuse = vec3(0.0);
    outRest = material.ambient * ambientLight;
    addLight(N, V, normalize(-dirLightDirection), 1.0, dirLightColour, dirLightColour,
             outDiffuse, outRest);
    for (int i = 0; i < min(numPointLights, NR_POINT_LIGHTS); i++) {
        vec3 toLight = pointLights[i].position - P;
        float d = length(toLight);
        float a = 1.0 / max(pointLights[i].constant + pointLights[i].linear * d +
                            pointLights[i].quadratic * d * d, 1e-12);
        addLight(N, V, toLight / d, a, pointLights[i].diffuse, pointLights[i].specular,
                 outDiffuse, outRest);
    }
}

void main()
{
    vec3 P = vec3(model * vec4(aPos, 1.0));
    vec3 N = normalize(normalMatrix * aNormal);
    vec3 V = normalize(viewPos - P);
    shade(P, N, V, FrontDiffuse, FrontRest);
    shade(P, -N, V, BackDiffuse, BackRest);
    TexCoords = aTexCoords;
    gl_Position = projection * view * vec4(P, 1.0);
}
