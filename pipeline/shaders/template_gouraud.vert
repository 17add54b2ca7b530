// A correct Gouraud vertex stage for `shadediff validate` (shader interface
// 1, docs/shader-interface.md): the model once per vertex, the colours
// interpolated by the fragment stage (shadediff shader-template --gouraud).
//   shadediff validate SCENE --vertex this.vert --fragment gouraud.frag
//
// Inputs: sd_in_position, sd_in_normal (unit), sd_in_uv (world space);
// uniforms as in the fragment stage, plus sd_clip_from_world. shadediff sets
// gl_Position = sd_clip_from_world * vec4(sd_in_position, 1) before your
// main() and passes sd_position, sd_normal, sd_uv on; your own outputs go to
// your fragment stage.
out vec3 frontColour, backColour;  // both sides: the fragment picks one
out vec3 frontRest, backRest;      // the same without kd, for the texture

float guardedPow(float x, float e) {
    if (e <= 0.0) return 1.0;
    if (x <= 0.0) return 0.0;
    return pow(min(x, 1.0), e);
}

vec3 shade(vec3 P, vec3 N, vec3 kd) {
    vec3 V = normalize(sd_eye - P);
    vec3 colour = sd_material.ka * sd_ambient;
    for (int i = 0; i < sd_light_count; ++i) {
        SdLight light = sd_lights[i];
        vec3 L;
        float factor = 1.0;
        if (light.type == SD_DIRECTIONAL) {
            L = -light.direction;
        } else {
            vec3 toLight = light.position - P;
            float d = length(toLight);
            L = toLight / max(d, 1e-20);
            vec3 k = light.attenuation;
            factor = 1.0 / max(k.x + k.y * d + k.z * d * d, 1e-12);
            if (light.type == SD_SPOT) {
                float cosTheta = dot(-L, light.direction);
                if (cosTheta < light.cos_cutoff)
                    factor = 0.0;
                else if (light.falloff == SD_SMOOTH && light.cos_inner > light.cos_cutoff)
                    factor *= smoothstep(light.cos_cutoff, light.cos_inner, cosTheta);
                else if (light.falloff == SD_EXPONENT)
                    factor *= guardedPow(cosTheta, light.exponent);
            }
        }
        float NdotL = dot(N, L);
        if (NdotL <= 0.0) continue;
        float S = SD_REFLECTION == SD_PHONG
                      ? guardedPow(max(dot(reflect(-L, N), V), 0.0), sd_material.ns)
                      : guardedPow(max(dot(N, normalize(L + V)), 0.0), sd_material.ns);
        colour += factor * (kd * light.diffuse * NdotL + sd_material.ks * light.specular * S);
    }
    return colour;
}

void main() {
    vec3 N = normalize(sd_in_normal);
    vec3 B = SD_TWO_SIDED ? -N : N;  // the back side's normal
    frontColour = shade(sd_in_position, N, sd_material.kd);
    backColour = shade(sd_in_position, B, sd_material.kd);
    frontRest = shade(sd_in_position, N, vec3(0.0));
    backRest = shade(sd_in_position, B, vec3(0.0));
}
