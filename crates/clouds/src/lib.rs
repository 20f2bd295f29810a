//! Metaball clouds as the seed's modelling report builds them, without its defects:
//! metaballs (centre, radius) summed into a scalar field by one of three functions
//! ([`FieldFunction`]: inverse square, Wyvill's polynomial with compact support, the
//! modified Wyvill), each normalised so that a lone ball of radius R at the default
//! threshold is a sphere of radius R; marching cubes over a grid of the field's
//! bounds ([`Mesher`]), with vertices shared between cells, normals from central
//! differences, and re-meshing of only the chunks a change touches; growth rounds
//! that put smaller balls on a random share of the mesh's triangles ([`grow`]);
//! clouds as JSON ([`Cloud`]) and meshes as OBJ; and the clouds as a participating
//! medium ([`volume`]: density, transmittance and in-scattering by a ray march, the
//! CPU reference of a volumetric render, with [`noise`]'s Perlin-Worley erosion).
//!
//! ```
//! use clouds::{Cloud, Metaball, Mesher};
//! let mut cloud = Cloud::new(clouds::FieldFunction::Wyvill);
//! cloud.balls.push(Metaball { center: glam::Vec3::ZERO, radius: 1.0 });
//! let mesh = Mesher::new(&cloud).unwrap().mesh();
//! assert!(mesh.is_closed());
//! ```

mod cloud;
mod field;
mod growth;
mod mesh;
mod mesher;
pub mod noise;
mod progress;
mod tables;
pub mod vdb;
pub mod volume;

pub use cloud::{Cloud, CloudError, MAX_BALLS, MAX_FILE_BYTES, MAX_GRID, MAX_POINTS, Metaball};
pub use field::FieldFunction;
pub use growth::{GrowthParams, grow};
pub use mesh::CloudMesh;
pub use mesher::{CHUNK, Changes, Mesher};
pub use progress::Progress;
