// Tone mapping of raytrace.comp (crates/raytrace tone.rs has the same on the CPU).

// The sRGB encoding of a linear value in [0, 1].
float srgb(float c) {
    return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

// The filmic curve (Narkowicz's fit of ACES) of an exposed linear colour: 0 stays 0,
// and large values approach 2.51 / 2.43. Values are bounded first, past where the
// curve exceeds 1 (FILMIC_SATURATION, interface/raytrace.glsl), so that their squares
// stay finite.
vec3 filmic(vec3 exposed) {
    vec3 v = clamp(exposed, vec3(0.0), vec3(FILMIC_SATURATION));
    return (v * (2.51 * v + 0.03)) / (v * (2.43 * v + 0.59) + 0.14);
}
