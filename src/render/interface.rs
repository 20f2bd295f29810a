//! The Rust side of `shaders/interface.rs`: the constants, block layouts and binding
//! tables the shaders share with Rust, from the one description build.rs turns into
//! the shaders' `interface/<module>.glsl` headers. Every struct is `#[repr(C)]` with
//! a compile-time assertion that each field sits at its std140 (and std430) offset.

/// The Rust type of an interface field type.
macro_rules! rust_type {
    (vec4) => {
        [f32; 4]
    };
    (uvec4) => {
        [u32; 4]
    };
    (ivec4) => {
        [i32; 4]
    };
    (mat4) => {
        [[f32; 4]; 4]
    };
    ($block:ident) => {
        $block
    };
}

/// The Rust type of an interface field, an array of `rust_type` for `[N]`.
macro_rules! rust_field {
    ($ty:ident) => {
        rust_type!($ty)
    };
    ($ty:ident [$len:tt]) => {
        [rust_type!($ty); $len as usize]
    };
}

/// The Rust type of an interface constant type.
macro_rules! rust_const {
    (uint) => {
        u32
    };
    (int) => {
        i32
    };
    (float) => {
        f32
    };
}

/// The descriptor kind of an interface binding kind.
macro_rules! descriptor_kind {
    (uniform) => {
        gpu::DescriptorKind::UniformBuffer
    };
    (storage) => {
        gpu::DescriptorKind::StorageBuffer
    };
    (storage_image) => {
        gpu::DescriptorKind::StorageImage
    };
    (sampled) => {
        gpu::DescriptorKind::SampledImage
    };
}

macro_rules! interface {
    ($(
        $(#[doc = $mdoc:literal])*
        mod $module:ident {
            consts { $( $(#[doc = $cdoc:literal])* $cname:ident : $cty:ident = $cval:literal; )* }
            structs { $(
                $(#[doc = $sdoc:literal])*
                $sname:ident { $( $(#[doc = $fdoc:literal])* $field:ident : $fty:ident $([$len:tt])? ),* $(,)? }
            )* }
            bindings { $( $(#[doc = $bdoc:literal])* $bname:ident = $bval:literal : $bkind:ident; )* }
        }
    )*) => {$(
        $(#[doc = $mdoc])*
        #[allow(dead_code)]
        pub mod $module {
            // The blocks and constants of `common`.
            #[allow(unused_imports)]
            use super::*;

            $( $(#[doc = $cdoc])* pub const $cname: rust_const!($cty) = $cval; )*

            $(
                $(#[doc = $sdoc])*
                #[repr(C)]
                #[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
                pub struct $sname { $( $(#[doc = $fdoc])* pub $field: rust_field!($fty $([$len])?), )* }

                // Every field a multiple of 16 bytes, one after the other: the offsets
                // std140 and std430 give them.
                const _: () = {
                    let mut offset = 0;
                    $(
                        assert!(std::mem::offset_of!($sname, $field) == offset);
                        assert!(std::mem::size_of::<rust_type!($fty)>() % 16 == 0);
                        offset += std::mem::size_of::<rust_field!($fty $([$len])?)>();
                    )*
                    assert!(std::mem::size_of::<$sname>() == offset);
                };
            )*

            /// The binding numbers.
            pub mod binding {
                $( $(#[doc = $bdoc])* pub const $bname: u32 = $bval; )*
            }

            /// The descriptor set layout: every binding, in set 0.
            pub const BINDINGS: &[gpu::Binding] = &[
                $( gpu::Binding {
                    name: stringify!($bname),
                    number: $bval,
                    kind: descriptor_kind!($bkind),
                }, )*
            ];
        }
    )*};
}

include!("../../shaders/interface.rs");

#[allow(unused_imports)]
use common::*;

impl common::Segment {
    /// The shader's form of a segment: the radius in `a.w`, the reach in `b.w`.
    pub fn of(s: &::raytrace::TraceSegment) -> Self {
        Self {
            a: s.a.extend(s.w).to_array(),
            b: s.b.extend(s.reach).to_array(),
        }
    }
}

// The constants the CPU reference defines, equal to the shaders'.
const _: () = {
    assert!(common::TILE == ::raytrace::TILE);
    assert!(common::GLOW_PEAK == ::raytrace::GLOW_PEAK);
    assert!(common::MIN_GLOW_WIDTH == ::raytrace::MIN_GLOW_WIDTH);
    assert!(raytrace::POOL as usize == ::raytrace::POOL);
    assert!(raytrace::EPSILON == ::raytrace::EPSILON);
    assert!(raytrace::FILMIC_SATURATION == ::raytrace::FILMIC_SATURATION);
    assert!(common::MAX_SPARK_LIGHTS > 0);
};
