// What the shaders share with the Rust that drives them, written once: constants,
// the layout of every block they read, and each compute pass's bindings.
//
// Two readers expand the `interface!` below with their own macro:
// - build.rs writes `interface/<module>.glsl` for each module, which the shaders
//   include (`#include "interface/raytrace.glsl"`): `const` declarations, the
//   structs, and a `<NAME>_BINDING` define for each binding;
// - src/render/interface.rs writes Rust: the constants, `#[repr(C)]` structs with
//   compile-time assertions that each field's offset is the std140 and std430 one, and
//   a `gpu::Binding` table that builds the pass's descriptor set layout.
//
// Fields are `vec4`, `uvec4`, `ivec4`, `mat4` or a struct above, optionally as an array
// `[N]`: types whose size is a multiple of 16 bytes, so that `#[repr(C)]` packs them
// exactly as both GLSL layouts do.

interface! {
    /// Shared by every shader.
    mod common {
        consts {
            /// A screen tile's side in pixels: the glow's workgroup is TILE x TILE,
            /// raytrace's TILE / 2 x TILE / 2 invocations of 2 x 2 pixels
            /// (`raytrace::TILE`).
            TILE: uint = 16;
            /// The paper's glow: its peak (`raytrace::GLOW_PEAK`).
            GLOW_PEAK: float = 0.08;
            /// The glow's least width (`raytrace::MIN_GLOW_WIDTH`).
            MIN_GLOW_WIDTH: float = 0.08;
            /// The spark's own lights a frame has at most.
            MAX_SPARK_LIGHTS: int = 16;
        }
        structs {
            /// A bolt segment from a to b.
            Segment {
                /// w: the radius.
                a: vec4,
                /// w: the reach, beyond which the segment adds nothing.
                b: vec4,
            }
            /// A point light of the raster scene.
            GpuLight {
                /// xyz: the world position.
                position: vec4,
                /// rgb: the intensity.
                color: vec4,
            }
            /// The raster scene's per-frame uniforms (set 0, binding 0).
            FrameUniforms {
                view_proj: mat4,
                camera_position: vec4,
                lights: GpuLight[3],
                spark_lights: GpuLight[MAX_SPARK_LIGHTS],
                /// x: how many spark lights are on.
                spark_light_count: ivec4,
            }
            /// The raster scene's per-draw push constants: 128 bytes, the least every
            /// Vulkan device offers.
            DrawPush {
                model: mat4,
                ambient: vec4,
                diffuse: vec4,
                /// rgb, shininess in w.
                specular: vec4,
                emission: vec4,
            }
        }
        bindings {}
    }
    /// The lightning paper's renderer (raytrace.comp).
    mod raytrace {
        consts {
            /// Every pixel visits every segment.
            BRUTE_FORCE: uint = 1;
            /// The scene's primitives are shaded and lit.
            SCENE: uint = 2;
            /// sRGB-encoded output.
            SRGB: uint = 4;
            /// A filmic tone curve of the exposed value.
            EXPOSURE: uint = 8;
            /// The dispatch's tiles hold no segment: the segment loop is left out.
            NO_SEGMENTS: uint = 16;
            /// Each pixel's light is shared in its 2 x 2 quad (`raytrace::shared_light`).
            SHARED_LIGHT: uint = 32;
            /// The dispatch's tiles see no primitive and hold no segment: black, unshaded.
            EMPTY: uint = 64;
            /// The rows of pixels a row of the workgroup's invocations shades.
            BAND: uint = 2;
            /// Light points in the pool (`raytrace::POOL`).
            POOL: uint = 1024;
            /// Shadow and hit tests ignore distances below this (`raytrace::EPSILON`).
            EPSILON: float = 1e-3;
            /// Exposed values are bounded by this before the filmic curve
            /// (`raytrace::FILMIC_SATURATION`).
            FILMIC_SATURATION: float = 1e6;
        }
        structs {
            /// The render's parameters.
            Params {
                /// w: unused.
                eye: vec4,
                /// w: tan(fovy / 2).
                forward: vec4,
                /// w: the aspect ratio.
                right: vec4,
                up: vec4,
                channel_color: vec4,
                glow_color: vec4,
                /// w: the light's power.
                light_color: vec4,
                /// w: the bolt's total length.
                ambient: vec4,
                /// The width, height, tiles across and the segment count.
                size: uvec4,
                /// x: the bands, y: light samples, z: the seed.
                counts: uvec4,
                /// x: the exposure, y: 1 / light samples.
                tone: vec4,
                /// The packed pool's origin (crates/raytrace packed_pool.rs).
                pool_origin: vec4,
                /// The packed pool's step.
                pool_step: vec4,
            }
            /// A scene primitive.
            Primitive {
                /// A sphere's centre and radius, a plane's normal and offset, a box's min.
                a: vec4,
                /// A box's max.
                b: vec4,
                /// w: 0 sphere, 1 plane, 2 box.
                albedo: vec4,
            }
        }
        bindings {
            /// `Params`.
            PARAMS = 0: uniform;
            /// The segments.
            SEGMENTS = 1: storage;
            /// Where each band's, then each tile's, list of segments starts.
            OFFSETS = 2: storage;
            /// The lists of segments.
            INDICES = 3: storage;
            /// POOL light points, a packed word each.
            LIGHT_POOL = 4: uniform;
            /// The primitives, sorted by kind.
            PRIMITIVES = 5: uniform;
            /// The tiles in dispatch order.
            ORDER = 6: storage;
            /// The packed RGBA8 pixels.
            PIXELS = 7: storage;
        }
    }
    /// The live glow of a spark (spark_glow.glsl).
    mod spark_glow {
        consts {}
        structs {
            /// The glow's uniforms.
            GlowUniforms {
                inverse_view_proj: mat4,
                eye: vec4,
                /// The width, height (of the glow image), tiles across and the segment
                /// count.
                size: uvec4,
                /// x: the frame's pixels a side per glow pixel (the depth is read at
                /// the glow pixel times x).
                scale: uvec4,
            }
            /// A bolt's colours: every segment of it is drawn in them.
            BoltColors {
                /// rgb: the channel's.
                channel: vec4,
                /// rgb: the glow's.
                glow: vec4,
            }
        }
        bindings {
            /// `GlowUniforms`.
            UNIFORMS = 0: uniform;
            /// The segments.
            SEGMENTS = 1: storage;
            /// Where each tile's list of segments starts.
            OFFSETS = 2: storage;
            /// The lists of segments.
            INDICES = 3: storage;
            /// The raster frame's depth.
            DEPTH = 4: sampled;
            /// The glow, written.
            GLOW = 5: storage_image;
            /// The tiles of the bolt's span, one workgroup each.
            ACTIVE = 6: storage;
            /// Each bolt's `BoltColors`.
            PALETTE = 7: storage;
            /// Each segment's bolt: its entry in the palette.
            BOLT_OF = 8: storage;
        }
    }
    /// The raster scene's shaders (frame.glsl).
    mod raster {
        consts {}
        structs {}
        bindings {
            /// `FrameUniforms`, in the vertex and fragment shaders.
            FRAME = 0: uniform;
        }
    }
    /// The full-screen pass that adds the glow to the frame (glow_composite.frag).
    mod glow_composite {
        consts {}
        structs {}
        bindings {
            /// The glow image.
            GLOW = 0: sampled;
        }
    }
    /// The volumetric clouds' ray march (volume_march.comp), the CPU reference's
    /// medium (`clouds::volume`) on baked textures.
    mod volume {
        consts {
            /// The march's workgroup side, in pixels.
            VOLUME_TILE: uint = 8;
            /// The most of Wrenninge's octaves (`clouds::volume::MAX_OCTAVES`).
            MAX_OCTAVES: uint = 8;
            /// The side, in voxels, of the bricks the march skips when empty
            /// (`clouds::volume::BRICK`).
            BRICK: uint = 8;
            /// The erosion's constants (`clouds::volume::erosion`): the detail's
            /// tile and erosion as shares of the base's, how far the base noise
            /// pushes the detail, the base's fade and the billows' height.
            DETAIL_SHARE: float = 0.2;
            DETAIL: float = 1.0;
            DISTORTION: float = 0.15;
            BASE_FADE: float = 0.12;
            BILLOW_HEIGHT: float = 0.6;
        }
        structs {
            VolumeUniforms {
                inverse_view_proj: mat4,
                /// xyz: the eye.
                eye: vec4,
                /// xyz: the baked box's low corner.
                lo: vec4,
                /// xyz: the baked box's high corner.
                hi: vec4,
                /// x scattering, y extinction (both at density 1, scaled), z the
                /// forward lobe's g, w the back's.
                medium: vec4,
                /// x the forward lobe's share; y, z, w Wrenninge's a, b, c.
                octaves: vec4,
                /// xyz towards the sun (unit); w the octaves.
                sun_direction: vec4,
                /// rgb the sun; w 1 when the bolts light the medium (0: none).
                sun: vec4,
                /// rgb the sky.
                sky: vec4,
                /// x the ground's height, y 1 when there is a ground, z the share of
                /// the sky's light on it.
                ground: vec4,
                /// rgb the ground's albedo.
                ground_albedo: vec4,
                /// The ground map's x and z range: x0, z0, x1, z1.
                ground_box: vec4,
                /// The width, height, the steps a ray and the jitter's seed.
                size: uvec4,
                /// x the erosion's strength (0: none), y the base noise's tiles per
                /// unit length, z the clouds' lowest point.
                erosion: vec4,
                /// Which pixels this dispatch marches: each invocation takes a block
                /// of x by x pixels and marches the one at offset (y, z) in it; w 1
                /// when it writes its result over the whole block (a preview, at half
                /// the steps).
                pattern: uvec4,
            }
        }
        bindings {
            /// `VolumeUniforms`, in a storage buffer rather than a uniform block:
            /// lavapipe inlines the uniforms that an `if` or a loop's end reads
            /// (the eye's height, the ground, the octaves) and compiles the shader
            /// again for every new value, so a moving camera cost an LLVM compile
            /// (about a second) a frame whenever Mesa's disk cache missed.
            UNIFORMS = 0: storage;
            /// The baked medium: r the density, g the optical depth to the sun.
            MEDIUM = 1: sampled;
            /// The bolts' in-scattered light (rgb), a coarser grid over the same box.
            BOLT_LIGHT = 2: sampled;
            /// The ground map: rgb the bolts' irradiance.
            GROUND = 3: sampled;
            /// The raster frame's depth: the march stops at what is drawn.
            DEPTH = 4: sampled;
            /// The bolts' glow (`spark_glow`): rgb its light, a the distance along the
            /// ray of what it shows.
            GLOW = 5: sampled;
            /// The light scattered to the eye, linear and premultiplied by alpha, as
            /// eight half floats (`packHalf2x16` pairs): the sun's, the sky's and
            /// the ground's rgb and a = 1 - transmittance; the bolts' rgb at unit
            /// power (the ground's included) and the transmittance from the eye to
            /// the glow's depth, or -1 where the glow's texel holds no glow. The
            /// composite scales the bolts' by the flash.
            IMAGE = 6: storage_image;
            /// Each brick of `BRICK`^3 voxels: r above 0 where a sample in it may see
            /// density.
            BRICKS = 7: sampled;
            /// The erosion's base noise (Perlin-Worley) and detail noise (Worley),
            /// tiles sampled with repeat (`clouds::volume::erosion::NoiseTile`).
            BASE_NOISE = 8: sampled;
            DETAIL_NOISE = 9: sampled;
        }
    }
    /// The clouds' density baked from their balls (field_bake.comp), the CPU
    /// reference's `clouds::volume::Volume::densities` on the GPU.
    mod field_bake {
        consts {
            /// The bake's workgroup side, in voxels.
            FIELD_TILE: uint = 4;
            /// The side, in voxels, of the bricks the balls are binned by
            /// (`clouds::volume::BRICK`).
            FIELD_BRICK: uint = 8;
        }
        structs {
            FieldParams {
                /// xyz: the grid's low corner; w: the edge the density rises over,
                /// as a share of the threshold.
                lo: vec4,
                /// xyz: a voxel's size.
                voxel: vec4,
                /// xyz: the first voxel baked; w: the balls.
                origin: uvec4,
                /// xyz: the voxels baked along each axis.
                extent: uvec4,
                /// xyz: the grid's bricks along each axis.
                bricks: uvec4,
            }
            /// A ball (`clouds::volume::BinnedBall`).
            FieldBall {
                /// xyz: the centre; w: the support radius squared.
                center: vec4,
                /// x: the cloud; y: its field function (0 inverse square, 1 Wyvill,
                /// 2 modified Wyvill); z: its threshold's bits.
                cloud: uvec4,
            }
        }
        bindings {
            /// `FieldParams`.
            PARAMS = 0: uniform;
            /// Every `FieldBall`, cloud by cloud.
            BALLS = 1: storage;
            /// Each brick's first index into `INDICES`, and one past the last brick's.
            OFFSETS = 2: storage;
            /// The bricks' balls.
            INDICES = 3: storage;
            /// The density of each voxel baked, x fastest.
            DENSITY = 4: storage;
        }
    }
    /// The full-screen pass that lays the clouds over the frame (volume_composite.frag).
    mod volume_composite {
        consts {}
        structs {
            /// The composite's push constants: what changes without a new march.
            CompositePush {
                /// x the exposure the light is tone mapped by; y what the bolts'
                /// light in the clouds is multiplied by, z their glow (a flash's
                /// moment).
                scale: vec4,
            }
        }
        bindings {
            /// The march's light (volume's `IMAGE`).
            LIGHT = 0: sampled;
            /// The bolts' glow at unit brightness: rgb its light.
            GLOW = 1: sampled;
        }
    }
    /// The gpu crate's checks (tests/gpu_features.rs): check_fill.comp.
    mod check_fill {
        consts {}
        structs {}
        bindings {
            /// The values filled and doubled.
            VALUES = 0: storage;
        }
    }
    /// check_sample.comp: 2-D and 3-D images read through samplers.
    mod check_sample {
        consts {}
        structs {}
        bindings {
            FLAT = 0: sampled;
            VOLUME = 1: sampled;
            /// The texels read.
            TEXELS = 2: storage;
        }
    }
    /// check_fragment.frag: a fragment shader that samples an image and writes a
    /// storage image.
    mod check_fragment {
        consts {}
        structs {}
        bindings {
            SOURCE = 0: sampled;
            WRITTEN = 1: storage_image;
        }
    }
}
