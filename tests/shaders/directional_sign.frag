// Bug: the directional light direction used as L (directional-sign).

float spotFactor(SdLight l, vec3 L) {
    float c = dot(-L, l.direction);
    if (c < l.cos_cutoff) return 0.0;
    switch (l.falloff) {
        case SD_SMOOTH: return smoothstep(l.cos_cutoff, l.cos_inner, c);
        case SD_EXPONENT: return pow(c, l.exponent);
        default: return 1.0;
    }
}

// Direction to the light and the attenuation times the spot factor.
vec3 toLight(SdLight l, vec3 P, out float a) {
    if (l.type == SD_DIRECTIONAL) {
        a = 1.0;
        return normalize(l.direction);
    }
    vec3 d = l.position - P;
    float dist = length(d);
    vec3 L = d / dist;
    vec3 k = l.attenuation;
    a = 1.0 / (k.x + k.y * dist + k.z * dist * dist);
    if (l.type == SD_SPOT) a *= spotFactor(l, L);
    return L;
}

vec3 blinnPhong(vec3 N, vec3 L, vec3 V, SdLight l, vec3 kd) {
    float NdotL = dot(N, L);
    if (NdotL <= 0.0) return vec3(0.0);
    vec3 H = normalize(L + V);
    float NdotH = max(dot(N, H), 0.0);
    return kd * l.diffuse * NdotL + sd_material.ks * l.specular * pow(NdotH, sd_material.ns);
}

void main() {
    vec3 N = normalize(sd_normal);
    if (!gl_FrontFacing && SD_TWO_SIDED) N = -N;
    vec3 V = normalize(sd_eye - sd_position);
    vec3 kd = sd_has_texture ? sd_material.kd * texture(sd_texture, sd_uv).rgb : sd_material.kd;
    vec3 colour = sd_material.ka * sd_ambient;
    for (int i = 0; i < sd_light_count; ++i) {
        float a;
        vec3 L = toLight(sd_lights[i], sd_position, a);
        colour += a * blinnPhong(N, L, V, sd_lights[i], kd);
    }
    sd_colour = vec4(colour, 1.0);
}
