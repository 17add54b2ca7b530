// A correct fragment shader for `shadediff validate` (shader interface 1,
// docs/shader-interface.md). shadediff declares everything named sd_* / SD_*
// before this text; you write main(). Check it with:
//   shadediff validate SCENE --fragment this.frag --reflection phong|blinn-phong
//
// Inputs (world space): sd_position, sd_normal (interpolated, NOT unit
// length), sd_uv. Output: sd_colour (linear RGB, alpha 1; no gamma here).
// Uniforms: sd_eye, sd_ambient (Ia), sd_material {ka, kd, ks, ns, roughness,
// d}, sd_has_texture + sd_texture (map_Kd, multiplies kd), sd_light_count,
// sd_lights[i] {type, position, direction, diffuse, specular, attenuation
// (kc, kl, kq), cos_cutoff, cos_inner, exponent, falloff}.
// Constants: SD_REFLECTION (SD_PHONG or SD_BLINN_PHONG, from --reflection),
// SD_TWO_SIDED, light types SD_POINT / SD_DIRECTIONAL / SD_SPOT, spot
// falloffs SD_HARD / SD_SMOOTH / SD_EXPONENT.

// x^e with the model's guards: x^0 = 1, 0^e = 0 (GLSL's pow(0, e) is
// undefined for e <= 0).
float guardedPow(float x, float e) {
    if (e <= 0.0) return 1.0;
    if (x <= 0.0) return 0.0;
    return pow(min(x, 1.0), e);
}

// The spot cone factor: 0 outside the cone, else 1, smoothstep between the
// cutoff and inner cosines, or cos(theta)^exponent.
float spotFactor(SdLight light, vec3 L) {
    float cosTheta = dot(-L, light.direction);  // angle between the axis and the point
    if (cosTheta < light.cos_cutoff) return 0.0;   // both are cosines
    if (light.falloff == SD_SMOOTH && light.cos_inner > light.cos_cutoff)
        return smoothstep(light.cos_cutoff, light.cos_inner, cosTheta);
    if (light.falloff == SD_EXPONENT) return guardedPow(cosTheta, light.exponent);
    return 1.0;
}

void main() {
    // 1. The unit normal, turned towards the viewer on back faces.
    vec3 N = normalize(sd_normal);
    if (SD_TWO_SIDED && !gl_FrontFacing) N = -N;
    // 2. The unit view vector: from the point to the eye.
    vec3 V = normalize(sd_eye - sd_position);
    vec3 kd = sd_material.kd;
    if (sd_has_texture) kd *= texture(sd_texture, sd_uv).rgb;

    vec3 colour = sd_material.ka * sd_ambient;  // 3. ambient: ka Ia
    for (int i = 0; i < sd_light_count; ++i) {
        SdLight light = sd_lights[i];
        vec3 L;              // unit vector from the point to the light
        float factor = 1.0;  // attenuation a times spot factor s
        if (light.type == SD_DIRECTIONAL) {
            L = -light.direction;  // direction is where the light travels
        } else {
            vec3 toLight = light.position - sd_position;
            float d = length(toLight);
            L = toLight / max(d, 1e-20);
            vec3 k = light.attenuation;  // a = 1 / (kc + kl d + kq d^2)
            factor = 1.0 / max(k.x + k.y * d + k.z * d * d, 1e-12);
            if (light.type == SD_SPOT) factor *= spotFactor(light, L);
        }
        float NdotL = dot(N, L);
        if (NdotL <= 0.0) continue;  // 4. no diffuse, no specular from behind
        float S;
        if (SD_REFLECTION == SD_PHONG) {
            vec3 R = reflect(-L, N);  // 2 (N.L) N - L
            S = guardedPow(max(dot(R, V), 0.0), sd_material.ns);
        } else {
            vec3 H = normalize(L + V);
            S = guardedPow(max(dot(N, H), 0.0), sd_material.ns);
        }
        colour += factor * (kd * light.diffuse * NdotL + sd_material.ks * light.specular * S);
    }
    sd_colour = vec4(colour, 1.0);  // linear: shadediff encodes for display
}
