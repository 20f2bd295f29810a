use glam::Vec3;

/// The exposed values above which the filmic curve is 1 after clamping: bounding them
/// keeps its squares finite (an exposure of 1e25 made them infinite, the curve NaN and
/// the image black).
pub const FILMIC_SATURATION: f32 = 1e6;

/// The 8-bit value of a linear colour: clamped to [0, 1] (so the paper's PPM overflow
/// cannot happen), or with `exposure` the filmic curve of Narkowicz's ACES fit of
/// `exposure x value`; then sRGB-encoded when `srgb`. The shader does the same.
pub fn encode(value: Vec3, exposure: Option<f32>, srgb: bool) -> [u8; 3] {
    let mapped = match exposure {
        Some(e) => {
            let x = (value * e).clamp(Vec3::ZERO, Vec3::splat(FILMIC_SATURATION));
            (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)
        }
        None => value,
    }
    .clamp(Vec3::ZERO, Vec3::ONE);
    let out = if srgb {
        mapped.to_array().map(srgb_encode)
    } else {
        mapped.to_array()
    };
    out.map(|c| (c * 255.0 + 0.5) as u8)
}

fn srgb_encode(c: f32) -> f32 {
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// A binary PPM (P6) of tightly packed RGB8 pixels.
pub fn ppm(width: u32, height: u32, rgb: &[u8]) -> Vec<u8> {
    let mut out = format!("P6\n{width} {height}\n255\n").into_bytes();
    out.extend_from_slice(rgb);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_above_one_clamp_instead_of_overflowing() {
        assert_eq!(
            encode(Vec3::new(3.0, 1.0, -2.0), None, false),
            [255, 255, 0]
        );
        assert_eq!(encode(Vec3::splat(0.5), None, false), [128; 3]);
        assert_eq!(encode(Vec3::splat(0.5), None, true), [188; 3]);
        let filmic = encode(Vec3::splat(100.0), Some(1.0), false);
        assert!(filmic[0] >= 250);
        assert!(encode(Vec3::splat(0.1), Some(1.0), false)[0] < 40);
    }

    #[test]
    fn a_huge_exposure_saturates_instead_of_turning_black() {
        for exposure in [1e4, 1e20, 1e25, 1e30, f32::MAX] {
            assert_eq!(
                encode(Vec3::new(0.5, 0.01, 0.0), Some(exposure), false),
                [255, 255, 0],
                "{exposure}"
            );
        }
    }

    #[test]
    fn ppm_header() {
        let bytes = ppm(2, 1, &[1, 2, 3, 4, 5, 6]);
        assert!(bytes.starts_with(b"P6\n2 1\n255\n"));
        assert_eq!(bytes.len(), 11 + 6);
    }
}
