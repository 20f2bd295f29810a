//! The volumetric CPU reference (`clouds::volume`) as images, no Vulkan: storm's
//! default cumulus in sunlight, and at night lit by a bolt inside it. Written to
//! target/test-output; the night image is brightest about the bolt and falls with the
//! distance from it.

use clouds::volume::{Emitter, Volume, VolumeParams};
use frankenlab::logic::camera::{CameraRig, CameraView, Projection, SphericalCamera};
use frankenlab::programs::storm::default_cloud;
use glam::Vec3;
use rayon::prelude::*;

use crate::support;

const SIZE: (u32, u32) = (192, 108);

/// The image of `volume` over `background`, tone mapped, and each pixel's light.
fn render(volume: &Volume<'_>, lights: &[Emitter], background: Vec3) -> image::RgbaImage {
    let camera = SphericalCamera::framing(0.3, 0.25, Vec3::new(0.2, 0.5, 0.0), 3.2, {
        Projection::default().vertical_fov
    });
    let view = CameraView::of(&CameraRig::new(camera), SIZE.0, SIZE.1);
    let pixels: Vec<[u8; 4]> = (0..SIZE.0 * SIZE.1)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i % SIZE.0, i / SIZE.0);
            let (origin, direction) = view.ray(x as f32 + 0.5, y as f32 + 0.5, SIZE.0, SIZE.1);
            let jitter = ((x * 7 + y * 13) % 16) as f32 / 16.0;
            let r = volume.march(origin, direction, lights, jitter);
            let c = r.light + background * r.transmittance;
            let tone = |v: f32| ((1.0 - (-v).exp()) * 255.0).round() as u8;
            [tone(c.x), tone(c.y), tone(c.z), 255]
        })
        .collect();
    image::RgbaImage::from_raw(SIZE.0, SIZE.1, pixels.concat()).unwrap()
}

fn brightness(image: &image::RgbaImage, x: u32, y: u32) -> f32 {
    let p = image.get_pixel(x, y);
    f32::from(p[0]) + f32::from(p[1]) + f32::from(p[2])
}

#[test]
fn the_cumulus_in_sunlight_and_at_night_lit_by_a_bolt_inside() {
    let clouds = [default_cloud(0)];
    let params = VolumeParams {
        steps: 48,
        shadow_steps: 8,
        ..VolumeParams::default()
    };
    let day = render(
        &Volume::new(&clouds, params),
        &[],
        Vec3::new(0.32, 0.48, 0.72),
    );
    day.save(support::output_dir().join("volume-day.png"))
        .unwrap();
    let night_params = VolumeParams {
        sun: Vec3::ZERO,
        sky: Vec3::splat(0.02),
        ..params
    };
    let bolt = [-0.6f32, -0.3, 0.0]
        .map(|y| Emitter::point(Vec3::new(-1.0, y, 0.2), Vec3::new(6.0, 6.0, 9.0)));
    let night = Volume::new(&clouds, night_params);
    let lit = render(&night, &bolt, Vec3::splat(0.01));
    lit.save(support::output_dir().join("volume-night-bolt.png"))
        .unwrap();
    let dark = render(&night, &[], Vec3::splat(0.01));

    // The day: the cloud is brighter than the sky it hides.
    let (cx, cy) = (SIZE.0 / 2, SIZE.1 / 2);
    assert!(brightness(&day, cx, cy) > brightness(&day, 4, 4) + 60.0);
    // The night: lit about the bolt, less with the distance, dark without it.
    let camera = SphericalCamera::framing(0.3, 0.25, Vec3::new(0.2, 0.5, 0.0), 3.2, {
        Projection::default().vertical_fov
    });
    let view = CameraView::of(&CameraRig::new(camera), SIZE.0, SIZE.1);
    let ndc = view.view_proj().project_point3(bolt[1].start);
    let at = (
        ((ndc.x + 1.0) * 0.5 * SIZE.0 as f32) as u32,
        ((ndc.y + 1.0) * 0.5 * SIZE.1 as f32) as u32,
    );
    let near = brightness(&lit, at.0, at.1);
    let farther = brightness(&lit, at.0 + 40, at.1 - 20);
    assert!(
        near > farther + 30.0,
        "{near} about the bolt, {farther} farther"
    );
    assert!(farther >= brightness(&dark, at.0 + 40, at.1 - 20));
    assert!(
        brightness(&dark, at.0, at.1) < 15.0,
        "dark without the bolt"
    );
}
