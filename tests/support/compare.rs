//! Image comparison with tolerances. A reference lives in `tests/reference/NAME.png`;
//! `FRANKENLAB_BLESS=1 cargo test` writes the rendered image there instead of
//! comparing. On failure the actual image and a difference image (per-pixel largest
//! channel difference, amplified x4) are written under `target/test-output/`.

use std::path::PathBuf;

use image::RgbaImage;

/// How far an image may stray from its reference.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// Mean over pixels of the largest channel difference (0-255).
    pub mean: f64,
    /// The share of pixels whose largest channel difference exceeds `pixel`.
    pub outliers: f64,
    pub pixel: u8,
}

impl Default for Tolerance {
    fn default() -> Self {
        Self {
            mean: 1.5,
            outliers: 0.005,
            pixel: 40,
        }
    }
}

pub struct Difference {
    pub mean: f64,
    pub outliers: f64,
    pub image: RgbaImage,
}

impl std::fmt::Debug for Difference {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "mean {:.3}, outliers {:.4}%",
            self.mean,
            self.outliers * 100.0
        )
    }
}

pub fn difference(actual: &RgbaImage, reference: &RgbaImage, pixel: u8) -> Difference {
    assert_eq!(
        actual.dimensions(),
        reference.dimensions(),
        "image sizes differ"
    );
    let mut image = RgbaImage::new(actual.width(), actual.height());
    let mut total = 0u64;
    let mut over = 0u64;
    for ((a, r), d) in actual
        .pixels()
        .zip(reference.pixels())
        .zip(image.pixels_mut())
    {
        let diff = (0..3).map(|c| a[c].abs_diff(r[c])).max().unwrap_or(0);
        total += u64::from(diff);
        if diff > pixel {
            over += 1;
        }
        let shown = diff.saturating_mul(4);
        *d = image::Rgba([shown, shown, shown, 255]);
    }
    let n = f64::from(actual.width() * actual.height());
    Difference {
        mean: total as f64 / n,
        outliers: over as f64 / n,
        image,
    }
}

fn reference_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference")
        .join(format!("{name}.png"))
}

/// Compares `actual` with reference `name` (or blesses it), panicking with the
/// measured figures and the paths of the written images on failure.
pub fn assert_matches_reference(name: &str, actual: &RgbaImage, tolerance: Tolerance) {
    let out = super::output_dir();
    actual
        .save(out.join(format!("{name}.png")))
        .expect("writing the actual image");
    let path = reference_path(name);
    if std::env::var("FRANKENLAB_BLESS").is_ok_and(|v| v == "1") {
        actual.save(&path).expect("blessing the reference");
        eprintln!("blessed {}", path.display());
        return;
    }
    let reference = image::open(&path)
        .unwrap_or_else(|e| {
            panic!(
                "reference {} unreadable ({e}); bless it with FRANKENLAB_BLESS=1",
                path.display()
            )
        })
        .to_rgba8();
    let diff = difference(actual, &reference, tolerance.pixel);
    if diff.mean > tolerance.mean || diff.outliers > tolerance.outliers {
        let actual_path = out.join(format!("{name}-actual.png"));
        let diff_path = out.join(format!("{name}-difference.png"));
        actual.save(&actual_path).expect("writing the actual image");
        diff.image
            .save(&diff_path)
            .expect("writing the difference image");
        panic!(
            "{name} differs from {}: mean {:.3} (limit {}), {:.4}% of pixels over {} (limit {:.4}%); see {} and {}",
            path.display(),
            diff.mean,
            tolerance.mean,
            diff.outliers * 100.0,
            tolerance.pixel,
            tolerance.outliers * 100.0,
            actual_path.display(),
            diff_path.display()
        );
    }
}
