// The spark's own lights (ex5a to ex5c with the glow on): diffuse only, falling off
// with distance, summed at a point with normal `n`. Needs frame.glsl.

vec3 spark_light(vec3 position, vec3 n) {
    vec3 sum = vec3(0.0);
    for (int i = 0; i < frame.spark_light_count.x; ++i) {
        vec3 to_light = frame.spark_lights[i].position.xyz - position;
        float d2 = dot(to_light, to_light);
        float lambert = max(dot(n, to_light * inversesqrt(max(d2, 1e-8))), 0.0);
        sum += frame.spark_lights[i].color.rgb * lambert / (1.0 + d2);
    }
    return sum;
}
