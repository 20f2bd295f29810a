// The integer hash and the floats in [0, 1) made from it, as crates/raytrace light.rs
// computes them, bit for bit.

uint hash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

float unit_float(uint h) {
    return float(h >> 8u) * (1.0 / 16777216.0);
}
