//! The render mode's medium as OpenVDB (`--export-vdb FILE`, and F6 in a window):
//! a `density` grid on the bake's voxels with the world transform, the clouds'
//! density as the bake has it (before the look's density scale), and with
//! `--vdb-light` a second grid, `light`, the luminance of the bolts' light
//! in-scattered per unit of scattering, on its coarser voxels over the same box. The
//! file is written by `clouds::vdb`, whole or not at all.

use std::path::Path;

use anyhow::Context;
use clouds::Cloud;
use clouds::vdb::{VdbGrid, to_vdb};
use clouds::volume::{Emitter, LIGHT_VOXELS, Volume, VolumeParams};

use super::world::World;

/// What an export is made from (owned, so that F6 runs it off the frame thread).
pub struct VdbExport {
    pub clouds: Vec<Cloud>,
    pub params: VolumeParams,
    pub voxels: u32,
    /// The bolts, for a `light` grid; `None` for the density alone.
    pub emitters: Option<Vec<Emitter>>,
}

impl VdbExport {
    /// The world's medium at its look's voxels, with the bolts' light when `light`.
    pub fn of(world: &World, light: bool) -> Self {
        Self {
            clouds: world.clouds().cloned().collect(),
            params: world.look.volume,
            voxels: world.look.voxels,
            emitters: light.then(|| world.emitters()),
        }
    }

    /// The OpenVDB file's bytes: an error when there are no clouds to bake.
    pub fn bytes(&self) -> anyhow::Result<Vec<u8>> {
        let baked = Volume::new(&self.clouds, self.params)
            .bake(self.voxels)
            .context("no clouds to export as a volume")?;
        let mut grids = vec![VdbGrid {
            name: "density",
            grid: baked.grid,
            values: &baked.density,
        }];
        let light = self.emitters.as_ref().map(|emitters| {
            let light = baked.bolt_light(&self.params, emitters, LIGHT_VOXELS);
            let luminance = light
                .light
                .iter()
                .map(|l| 0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2])
                .collect::<Vec<f32>>();
            (light.grid, luminance)
        });
        if let Some((grid, values)) = &light {
            grids.push(VdbGrid {
                name: "light",
                grid: *grid,
                values,
            });
        }
        Ok(to_vdb(&grids))
    }

    /// Writes the file to `path`, whole or not at all.
    pub fn write(&self, path: &Path) -> anyhow::Result<()> {
        let bytes = self.bytes()?;
        crate::shell::files::write_bytes(path, &bytes)
            .with_context(|| format!("exporting {}", path.display()))
    }
}
