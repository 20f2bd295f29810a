//! Triangle and line meshes for frankenlab's scenes, with no Vulkan in them:
//! [`torus`], [`uv_sphere`], the parametric [`PartialCylinder`], [`plane`] and [`axes`].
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
mod cylinder;
mod error;
mod mesh;
mod plane;
mod sphere;
mod torus;

pub use axes::{LineVertex, axes};
pub use cylinder::{Axis, PartialCylinder};
pub use error::MeshError;
pub use mesh::{Mesh, Vertex};
pub use plane::plane;
pub use sphere::uv_sphere;
pub use torus::torus;
