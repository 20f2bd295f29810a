//! Pure logic, no Vulkan: cameras, the input interface, lights, materials, the scene
//! as data, and the animation helpers of the exercises. All of it is unit tested.

pub mod beam;
pub mod camera;
pub mod detail;
pub mod glow;
pub mod input;
pub mod light;
pub mod material;
pub mod random;
pub mod scene;
