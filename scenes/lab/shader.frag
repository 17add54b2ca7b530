#version 330 core
// A course's fragment shader (LearnOpenGL's "multiple lights", written to
// shadediff's model): one global ambient term; per light Lambert plus a
// Blinn-Phong highlight where N.L > 0, attenuation 1 / (kc + kl d + kq d^2),
// a spot cone with a hard, smoothstep or exponent edge. World space throughout.
out vec4 FragColor;

struct Material {
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
    float shininess;
    sampler2D diffuseMap;
    bool hasDiffuseMap;
};

struct DirLight {
    vec3 direction;
    vec3 diffuse;
    vec3 specular;
};

struct PointLight {
    vec3 position;
    float constant;
    float linear;
    float quadratic;
    vec3 diffuse;
    vec3 specular;
};

struct SpotLight {
    vec3 position;
    vec3 direction;
    float cutOff;       // cosines
    float innerCutOff;
    int falloff;        // 0 hard edge, 1 smoothstep from cutOff to innerCutOff, 2 (cos theta)^exponent
    float exponent;
    float constant;
    float linear;
    float quadratic;
    vec3 diffuse;
    vec3 specular;
};

#define NR_POINT_LIGHTS 4
#define NR_SPOT_LIGHTS 2

in vec3 FragPos;
in vec3 Normal;
in vec2 TexCoords;

uniform vec3 viewPos;
uniform vec3 ambientLight;
uniform Material material;
uniform DirLight dirLight;
uniform int numPointLights;
uniform PointLight pointLights[NR_POINT_LIGHTS];
uniform int numSpotLights;
uniform SpotLight spotLights[NR_SPOT_LIGHTS];

// x^e with 0^e = 0 and x^0 = 1.
float safePow(float x, float e)
{
    if (e <= 0.0) return 1.0;
    if (x <= 0.0) return 0.0;
    return pow(min(x, 1.0), e);
}

// Lambert and Blinn-Phong for the unit vector L to the light.
vec3 lightTerm(vec3 N, vec3 V, vec3 L, vec3 kd, vec3 diffuse, vec3 specular)
{
    float nl = dot(N, L);
    if (nl <= 0.0) return vec3(0.0);
    vec3 result = kd * diffuse * nl;
    vec3 H = L + V;
    if (length(H) > 1e-20)
        result += material.specular * specular * safePow(max(dot(N, normalize(H)), 0.0), material.shininess);
    return result;
}

float attenuation(float constant, float linear, float quadratic, float d)
{
    return 1.0 / max(constant + linear * d + quadratic * d * d, 1e-12);
}

void main()
{
    vec3 N = normalize(Normal);
    if (!gl_FrontFacing) N = -N;  // two-sided lighting
    vec3 V = normalize(viewPos - FragPos);
    vec3 kd = material.diffuse;
    if (material.hasDiffuseMap) kd *= texture(material.diffuseMap, TexCoords).rgb;

    vec3 result = material.ambient * ambientLight;
    result += lightTerm(N, V, normalize(-dirLight.direction), kd, dirLight.diffuse, dirLight.specular);
    for (int i = 0; i < min(numPointLights, NR_POINT_LIGHTS); i++) {
        vec3 toLight = pointLights[i].position - FragPos;
        float d = length(toLight);
        float a = attenuation(pointLights[i].constant, pointLights[i].linear, pointLights[i].quadratic, d);
        result += a * lightTerm(N, V, toLight / d, kd, pointLights[i].diffuse, pointLights[i].specular);
    }
    for (int i = 0; i < min(numSpotLights, NR_SPOT_LIGHTS); i++) {
        vec3 toLight = spotLights[i].position - FragPos;
        float d = length(toLight);
        vec3 L = toLight / d;
        float theta = dot(-L, spotLights[i].direction);
        float s = theta < spotLights[i].cutOff ? 0.0 : 1.0;
        if (s > 0.0 && spotLights[i].falloff == 1 && spotLights[i].innerCutOff > spotLights[i].cutOff)
            s = smoothstep(spotLights[i].cutOff, spotLights[i].innerCutOff, theta);
        if (s > 0.0 && spotLights[i].falloff == 2) s = safePow(theta, spotLights[i].exponent);
        float a = attenuation(spotLights[i].constant, spotLights[i].linear, spotLights[i].quadratic, d);
        result += a * s * lightTerm(N, V, L, kd, spotLights[i].diffuse, spotLights[i].specular);
    }
    FragColor = vec4(result, 1.0);
}
