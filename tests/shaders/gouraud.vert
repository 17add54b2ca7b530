#version 450
// Gouraud shading (correct): Phong's model per vertex, both sides.
out vec3 vFront;
out vec3 vBack;

vec3 lightAt(vec3 P, vec3 N, vec3 V) {
    vec3 sum = sd_material.ka * sd_ambient;
    for (int i = 0; i < sd_light_count; i++) {
        SdLight light = sd_lights[i];
        vec3 L = -light.direction;
        float att = 1.0;
        if (light.type != SD_DIRECTIONAL) {
            float d = distance(light.position, P);
            L = normalize(light.position - P);
            att = 1.0 / dot(light.attenuation, vec3(1.0, d, d * d));
            if (light.type == SD_SPOT) {
                float c = dot(-L, light.direction);
                if (c < light.cos_cutoff) att = 0.0;
                else if (light.falloff == SD_SMOOTH) att *= smoothstep(light.cos_cutoff, light.cos_inner, c);
                else if (light.falloff == SD_EXPONENT) att *= pow(c, light.exponent);
            }
        }
        float NdotL = dot(N, L);
        if (NdotL > 0.0) {
            float RdotV = max(dot(reflect(-L, N), V), 0.0);
            sum += att * (sd_material.kd * light.diffuse * NdotL +
                          sd_material.ks * light.specular * pow(RdotV, sd_material.ns));
        }
    }
    return sum;
}

void main() {
    vec3 N = normalize(sd_in_normal);
    vec3 V = normalize(sd_eye - sd_in_position);
    vFront = lightAt(sd_in_position, N, V);
    vBack = SD_TWO_SIDED ? lightAt(sd_in_position, -N, V) : vFront;
}
