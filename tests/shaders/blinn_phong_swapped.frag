#version 450 core
// Bug: asked for Phong, wrote the half vector (blinn-phong-swapped; run with --reflection phong).

void main()
{
    vec3 n = normalize(sd_normal);
    if (SD_TWO_SIDED && !gl_FrontFacing)
        n = -n;
    vec3 viewDir = normalize(sd_eye - sd_position);

    vec3 diffuseColour = sd_material.kd;
    if (sd_has_texture)
        diffuseColour = diffuseColour * texture(sd_texture, sd_uv).rgb;

    vec3 result = sd_material.ka * sd_ambient;

    for (int i = 0; i < sd_light_count; i++)
    {
        vec3 lightDir;
        float attenuation = 1.0;
        if (sd_lights[i].type == SD_DIRECTIONAL)
        {
            lightDir = normalize(-sd_lights[i].direction);
        }
        else
        {
            vec3 toLight = sd_lights[i].position - sd_position;
            float dist = length(toLight);
            lightDir = toLight / dist;
            attenuation = 1.0 / (sd_lights[i].attenuation.x + sd_lights[i].attenuation.y * dist +
                                 sd_lights[i].attenuation.z * dist * dist);
            if (sd_lights[i].type == SD_SPOT)
            {
                float theta = dot(-lightDir, sd_lights[i].direction);
                if (theta < sd_lights[i].cos_cutoff)
                    attenuation = 0.0;
                else if (sd_lights[i].falloff == SD_SMOOTH)
                    attenuation *= smoothstep(sd_lights[i].cos_cutoff, sd_lights[i].cos_inner, theta);
                else if (sd_lights[i].falloff == SD_EXPONENT)
                    attenuation *= pow(theta, sd_lights[i].exponent);
            }
        }

        float diff = max(dot(n, lightDir), 0.0);
        vec3 diffuse = diffuseColour * sd_lights[i].diffuse * diff;

        vec3 specular = vec3(0.0);
        if (diff > 0.0)
        {
            vec3 halfway = normalize(lightDir + viewDir);
            float spec = pow(max(dot(n, halfway), 0.0), sd_material.ns);
            specular = sd_material.ks * sd_lights[i].specular * spec;
        }
        result += attenuation * (diffuse + specular);
    }
    sd_colour = vec4(result, 1.0);
}
