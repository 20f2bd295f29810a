//! What one render of `shaders/raytrace.comp` sends to the GPU, worked out on the
//! CPU with no Vulkan: the segments and their band and tile lists, the light pool, the
//! primitives sorted by kind, the order the tiles are dispatched in and, for each run
//! of them, the specialization constants of its pipeline. `bolt_trace` encodes it.

use raytrace::{
    Basis, LightSampler, Method, Primitive as ScenePrimitive, RenderParams, Scene, TileLists,
    TraceSegment, bin, bin_cells, seen_tiles,
};

use super::interface::common::Segment;
use super::interface::raytrace::{
    BAND, BRUTE_FORCE, EMPTY, EXPOSURE, NO_SEGMENTS, POOL, Params, Primitive, SCENE, SHARED_LIGHT,
    SRGB,
};

/// The most primitives the uniform block holds: 16 KiB, the least any Vulkan device
/// allows a uniform buffer, of 48-byte primitives, less the one the shader's array
/// adds.
pub const MAX_GPU_PRIMITIVES: usize = 16384 / std::mem::size_of::<Primitive>() - 1;

/// Workgroups along one dimension of a dispatch that every device allows.
const MAX_GROUPS: u32 = 65535;

/// One dispatch: `count` tiles of the tile order from `first` on, by the pipeline of
/// `constants` (spheres, planes, boxes and flags).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dispatch {
    pub first: u32,
    pub count: u32,
    pub constants: [u32; 4],
}

impl Dispatch {
    /// The workgroups, a tile each, in rows of at most `MAX_GROUPS` (the shader
    /// leaves the spare ones of the last row idle).
    pub fn groups(&self) -> [u32; 3] {
        let rows = self.count.div_ceil(MAX_GROUPS);
        [self.count.div_ceil(rows), rows, 1]
    }
}

/// The buffers and dispatches of one render.
pub struct Plan {
    pub params: Params,
    pub segments: Vec<Segment>,
    /// Each band's list start, then each tile's, and the end: `indices[offsets[l] ..
    /// offsets[l + 1]]` is list l.
    pub offsets: Vec<u32>,
    pub indices: Vec<u32>,
    /// `POOL` packed light points (zero for a bolt of no length).
    pub light_pool: Vec<u32>,
    /// Sorted by kind, with one zeroed entry more (a GLSL array cannot be empty).
    pub primitives: Vec<Primitive>,
    /// Every tile: those that segments reach, then those that only see the scene,
    /// then those that see nothing.
    pub order: Vec<u32>,
    pub dispatches: Vec<Dispatch>,
    /// The bytes of the packed RGBA8 image.
    pub pixel_bytes: u64,
    /// Pixel-segment pairs visited (`Traced::pairs`).
    pub pairs: u64,
}

fn primitive(p: &ScenePrimitive) -> Primitive {
    let v4 = |v: glam::Vec3, w: f32| [v.x, v.y, v.z, w];
    match *p {
        ScenePrimitive::Sphere {
            centre,
            radius,
            albedo,
        } => Primitive {
            a: v4(centre, radius),
            b: [0.0; 4],
            albedo: v4(albedo, 0.0),
        },
        ScenePrimitive::Plane {
            normal,
            offset,
            albedo,
        } => Primitive {
            a: v4(normal, offset),
            b: [0.0; 4],
            albedo: v4(albedo, 1.0),
        },
        ScenePrimitive::Box { min, max, albedo } => Primitive {
            a: v4(min, 0.0),
            b: v4(max, 0.0),
            albedo: v4(albedo, 2.0),
        },
    }
}

/// The flags every dispatch of the render has.
fn flags(params: &RenderParams, method: Method) -> u32 {
    let scene = params.scene.is_some();
    [
        (method == Method::BruteForce, BRUTE_FORCE),
        (scene, SCENE),
        (params.srgb, SRGB),
        (params.exposure.is_some(), EXPOSURE),
        (params.shared_light && scene, SHARED_LIGHT),
    ]
    .into_iter()
    .filter(|&(on, _)| on)
    .fold(0, |all, (_, flag)| all | flag)
}

/// The primitives of `scene` sorted by kind for the shader's shadow loops (a stable
/// sort: the nearest hit among equally near ones may differ from the CPU's only on
/// exact ties), with one zeroed entry more, and the count of each kind.
fn sorted_primitives(scene: Option<&Scene>) -> anyhow::Result<(Vec<Primitive>, [u32; 3])> {
    let mut primitives: Vec<Primitive> = scene
        .map(|s| s.primitives.iter().map(primitive).collect())
        .unwrap_or_default();
    primitives.sort_by_key(|q| q.albedo[3] as u32);
    if primitives.len() > MAX_GPU_PRIMITIVES {
        anyhow::bail!(
            "the GPU renderer takes at most {MAX_GPU_PRIMITIVES} primitives; the scene has {}",
            primitives.len()
        );
    }
    let kinds = [0, 1, 2].map(|kind| {
        primitives
            .iter()
            .filter(|q| q.albedo[3] as u32 == kind)
            .count() as u32
    });
    primitives.push(Primitive::default());
    Ok((primitives, kinds))
}

/// The tile order and its dispatches: the tiles that segments reach, then those that
/// only see the scene, then those that see nothing (brute force: every tile, in one
/// dispatch with the segment loop), each run of them with its pipeline.
fn tile_order(
    params: &RenderParams,
    tiles: &TileLists,
    basis: &Basis,
    method: Method,
    warm: Option<u32>,
    kinds: [u32; 3],
) -> (Vec<u32>, Vec<Dispatch>) {
    let (width, height) = (params.width, params.height);
    let tile_count = tiles.offsets.len() - 1;
    let reached = |t: usize| {
        warm.is_some() || method == Method::BruteForce || tiles.offsets[t] < tiles.offsets[t + 1]
    };
    let seen = params
        .scene
        .as_ref()
        .map(|s| seen_tiles(s, params.camera.eye, basis, width, height));
    let sees = |t: u32| seen.as_ref().is_some_and(|seen| seen[t as usize]);
    let (mut order, rest): (Vec<u32>, Vec<u32>) =
        (0..tile_count as u32).partition(|&t| reached(t as usize));
    let (scenery, empty): (Vec<u32>, Vec<u32>) = rest.into_iter().partition(|&t| sees(t));
    let busy = order.len() as u32;
    let lit = scenery.len() as u32;
    order.extend(scenery);
    order.extend(empty);
    let flags = flags(params, method);
    let dispatches = [
        (0, busy, warm.unwrap_or(0)),
        (busy, lit, NO_SEGMENTS),
        (busy + lit, tile_count as u32 - busy - lit, EMPTY),
    ]
    .into_iter()
    .filter(|&(_, count, _)| count > 0)
    .map(|(first, count, extra)| Dispatch {
        first,
        count,
        constants: [kinds[0], kinds[1], kinds[2], flags | extra],
    })
    .collect();
    (order, dispatches)
}

/// The uniform block of the render: the camera, the colours, the sizes and counts,
/// the tone map and the light pool's grid.
fn uniforms(
    params: &RenderParams,
    basis: &Basis,
    sampler: &LightSampler,
    tiles_x: u32,
    counts: [u32; 2],
) -> Params {
    let (width, height) = (params.width, params.height);
    let [segments, band_count] = counts;
    let v4 = |v: glam::Vec3, w: f32| [v.x, v.y, v.z, w];
    Params {
        eye: v4(params.camera.eye, 0.0),
        forward: v4(basis.forward, basis.tan_half),
        right: v4(basis.right, width as f32 / height as f32),
        up: v4(basis.up, 0.0),
        channel_color: v4(params.channel_color, 0.0),
        glow_color: v4(params.glow_color, 0.0),
        light_color: v4(params.light_color, params.light_power),
        ambient: v4(
            params
                .scene
                .as_ref()
                .map_or(glam::Vec3::ZERO, |s| s.ambient),
            sampler.total_length,
        ),
        size: [width, height, tiles_x, segments],
        counts: [band_count, params.light_samples, params.seed, 0],
        tone: [
            params.exposure.unwrap_or(1.0),
            1.0 / params.light_samples as f32,
            0.0,
            0.0,
        ],
        pool_origin: v4(sampler.pool.origin, 0.0),
        pool_step: v4(sampler.pool.step, 0.0),
    }
}

/// The plan of rendering `segments` as `params` says, after validating them. With
/// `warm` (the `NO_SEGMENTS` and `EMPTY` bits of a pipeline to warm up), every tile
/// goes in one dispatch of that pipeline, and the image is not the render's.
pub fn plan(
    params: &RenderParams,
    segments: &[TraceSegment],
    method: Method,
    warm: Option<u32>,
) -> anyhow::Result<Plan> {
    params.validate(segments)?;
    let basis = params.camera.basis()?;
    let (width, height) = (params.width, params.height);
    let eye = params.camera.eye;
    let tiles = bin(segments, eye, &basis, width, height);
    // Each tile's lists twice: for the whole tile and for each band of its rows that
    // a row of its invocations shades (BAND pixels tall), the bands' first.
    let bands = bin_cells(segments, eye, &basis, width, height, BAND);
    let visited = bands.pairs();
    let (mut offsets, mut indices) = (bands.offsets, bands.indices);
    let band_count = offsets.len() as u32 - 1;
    offsets.pop();
    let band_pairs = indices.len() as u32;
    offsets.extend(tiles.offsets.iter().map(|o| o + band_pairs));
    indices.extend_from_slice(&tiles.indices);

    let (primitives, kinds) = sorted_primitives(params.scene.as_ref())?;
    let (order, dispatches) = tile_order(params, &tiles, &basis, method, warm, kinds);
    let sampler = LightSampler::new(segments, params.seed);
    let mut light_pool = sampler.pool.words.clone();
    light_pool.resize(POOL as usize, 0);
    let counts = [segments.len() as u32, band_count];
    let pairs = match method {
        Method::Tiled => visited,
        Method::BruteForce => u64::from(width) * u64::from(height) * segments.len() as u64,
    };
    Ok(Plan {
        params: uniforms(params, &basis, &sampler, tiles.tiles_x, counts),
        segments: segments.iter().map(Segment::of).collect(),
        offsets,
        indices,
        light_pool,
        primitives,
        order,
        dispatches,
        pixel_bytes: u64::from(width) * u64::from(height) * 4,
        pairs,
    })
}

#[cfg(test)]
mod tests {
    use glam::Vec3;
    use raytrace::{Camera, Scene};

    use super::*;

    fn params(width: u32, height: u32) -> RenderParams {
        let camera = Camera {
            eye: Vec3::new(0.0, 0.5, 3.0),
            target: Vec3::new(0.0, 0.5, 0.0),
            up: Vec3::Y,
            fovy_deg: 45.0,
        };
        RenderParams::new(width, height, camera)
    }

    fn bolt() -> Vec<TraceSegment> {
        vec![TraceSegment::new(
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::ZERO,
            0.02,
        )]
    }

    #[test]
    fn every_tile_is_dispatched_once_busy_ones_first() {
        let mut p = params(100, 70);
        p.scene = Some(Scene::paper());
        let plan = plan(&p, &bolt(), Method::Tiled, None).unwrap();
        let tiles = 7 * 5;
        let mut sorted = plan.order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..tiles).collect::<Vec<_>>());
        let counts: u32 = plan.dispatches.iter().map(|d| d.count).sum();
        assert_eq!(counts, tiles);
        let first = plan.dispatches[0];
        assert_eq!(first.first, 0);
        assert_eq!(first.constants[3] & (NO_SEGMENTS | EMPTY), 0);
        for pair in plan.dispatches.windows(2) {
            assert_eq!(pair[0].first + pair[0].count, pair[1].first);
        }
        // The tiles of the first run are those whose lists hold a segment.
        let band_count = plan.params.counts[0] as usize;
        for &t in &plan.order[..first.count as usize] {
            let l = band_count + t as usize;
            assert!(plan.offsets[l] < plan.offsets[l + 1]);
        }
    }

    #[test]
    fn the_scene_sets_the_flags_and_the_primitive_counts() {
        let mut p = params(64, 64);
        p.srgb = true;
        p.exposure = Some(2.0);
        assert_eq!(
            plan(&p, &bolt(), Method::Tiled, None).unwrap().dispatches[0].constants,
            [0, 0, 0, SRGB | EXPOSURE]
        );
        p.scene = Some(Scene::paper());
        p.shared_light = true;
        let plan = plan(&p, &bolt(), Method::BruteForce, None).unwrap();
        // Brute force: one dispatch of every tile, with the segment loop.
        assert_eq!(plan.dispatches.len(), 1);
        assert_eq!(plan.dispatches[0].count, 16);
        assert_eq!(
            plan.dispatches[0].constants,
            [
                2,
                1,
                1,
                BRUTE_FORCE | SCENE | SRGB | EXPOSURE | SHARED_LIGHT
            ]
        );
        // Spheres, then the plane, then the box, and one zeroed entry.
        let kinds: Vec<f32> = plan.primitives.iter().map(|q| q.albedo[3]).collect();
        assert_eq!(kinds, [0.0, 0.0, 1.0, 2.0, 0.0]);
        assert_eq!(plan.pairs, 64 * 64);
    }

    #[test]
    fn a_warm_up_is_one_dispatch_of_the_asked_pipeline() {
        let plan = plan(&params(40, 40), &bolt(), Method::Tiled, Some(EMPTY)).unwrap();
        assert_eq!(
            plan.dispatches,
            [Dispatch {
                first: 0,
                count: 9,
                constants: [0, 0, 0, EMPTY]
            }]
        );
    }

    #[test]
    fn the_uniforms_and_buffers_describe_the_render() {
        let plan = plan(&params(50, 30), &bolt(), Method::Tiled, None).unwrap();
        assert_eq!(plan.params.size, [50, 30, 4, 1]);
        assert_eq!(plan.params.counts[1], 16);
        assert_eq!(plan.light_pool.len(), POOL as usize);
        assert_eq!(plan.primitives, [Primitive::default()]);
        assert_eq!(plan.pixel_bytes, 50 * 30 * 4);
        assert_eq!(plan.segments[0].a, [0.0, 1.0, 0.0, 0.02]);
        assert_eq!(*plan.offsets.last().unwrap() as usize, plan.indices.len());
    }

    #[test]
    fn too_many_primitives_and_bad_parameters_are_refused() {
        let mut p = params(16, 16);
        let sphere = ScenePrimitive::Sphere {
            centre: Vec3::ZERO,
            radius: 1.0,
            albedo: Vec3::ONE,
        };
        let mut scene = Scene::paper();
        scene.primitives = vec![sphere; MAX_GPU_PRIMITIVES + 1];
        p.scene = Some(scene);
        let error = plan(&p, &bolt(), Method::Tiled, None).err().unwrap();
        assert!(error.to_string().contains("at most"), "{error}");
        let error = plan(&params(0, 16), &bolt(), Method::Tiled, None);
        assert!(error.is_err());
    }

    #[test]
    fn a_huge_dispatch_is_split_into_rows() {
        let d = Dispatch {
            first: 0,
            count: 200_000,
            constants: [0; 4],
        };
        let [x, y, z] = d.groups();
        assert!(x <= MAX_GROUPS && y == 4 && z == 1 && x * y >= 200_000);
    }
}
