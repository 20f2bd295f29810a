//! Triangle and line meshes for frankenlab's scenes, with no Vulkan in them:
//! [`torus`], [`uv_sphere`], the parametric [`PartialCylinder`], [`plane`], [`cuboid`], [`axes`] and
//! the [`tube`] swept along a polyline (lightning as geometry).
//!
//! Every triangle mesh is an indexed list of [`Vertex`] (position and unit normal),
//! counter-clockwise when seen from outside, with no degenerate triangles; closed
//! shapes are watertight (see [`Mesh::is_watertight`]).
//!
//! ```
//! let torus = mesh::torus(1.0, 0.25, 32, 16).unwrap();
//! assert_eq!(torus.vertices.len(), 32 * 16);
//! assert!(torus.is_watertight());
//! ```

mod axes;
mod cuboid;
mod cylinder;
mod error;
mod mesh;
mod plane;
mod sphere;
mod torus;
mod tube;

pub use axes::{LineVertex, axes};
pub use cuboid::cuboid;
pub use cylinder::{Axis, PartialCylinder};
pub use error::MeshError;
pub use mesh::{Mesh, Vertex};
pub use plane::plane;
pub use sphere::uv_sphere;
pub use torus::torus;
pub use tube::{MAX_MITRE_TURN_DEG, MAX_SIDES, STEP_RATIO, Tube, tube};
