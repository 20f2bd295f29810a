//! storm's passes: the raster pass, the bolts' glow over it and the volumetric
//! clouds (the render mode), built once for the device.

use std::sync::{Arc, Mutex};

use crate::render::field_bake::FieldBake;
use crate::render::spark_glow::{GlowBolt, GlowTo, Glowed, SparkGlow};
use crate::render::volume_pass::VolumePass;
use crate::render::{Frame, GpuSetup, RasterPass};
use crate::shell::stdout::note;

use super::bake;
use super::world::World;

/// storm's passes, and what their recording keeps from frame to frame.
pub struct StormGpu {
    pub raster: RasterPass,
    glow: SparkGlow,
    /// The render mode's glow of a flash's leader while it grows, kept beside the
    /// whole bolts' (whose depths the march reads).
    leader: SparkGlow,
    /// Frames drawn without the glow because its lists did not fit (said once).
    glow_left_out: u64,
    pub volume: VolumePass,
    /// The clouds' densities, baked by a compute pass (on the bake's thread in a
    /// window).
    pub field: bake::SharedDensities,
    /// Frames are shown as they come (`GpuSetup::interactive`).
    pub interactive: bool,
}

impl StormGpu {
    /// The passes for the world's scene, refused when the device's 3-D images cannot
    /// hold the look's bake.
    pub fn new(setup: &GpuSetup<'_>, world: &World) -> anyhow::Result<Self> {
        super::look::fits_device(
            world.look.voxels,
            setup.device.info().max_image_dimension_3d,
        )
        .map_err(crate::shell::run::BadParameters)?;
        Ok(Self {
            raster: RasterPass::new(setup, &world.scene)?,
            glow: SparkGlow::new(setup)?,
            leader: SparkGlow::new(setup)?,
            glow_left_out: 0,
            volume: VolumePass::new(setup)?,
            field: Arc::new(Mutex::new(FieldBake::new(setup.device)?)),
            interactive: setup.interactive,
        })
    }

    /// Records the bolts' glow `to` the frame or kept: whether it was drawn (a glow
    /// whose lists do not fit is left out, and said once).
    pub fn glow(
        &mut self,
        frame: &mut Frame<'_>,
        bolts: &[GlowBolt],
        to: GlowTo,
    ) -> anyhow::Result<bool> {
        let glowed = self.glow.record(frame, bolts, to)?;
        Ok(self.drawn(glowed))
    }

    /// Records the glow of a flash's leader, kept at 1 / `scale` of the frame's
    /// resolution: its image, if it was drawn.
    pub fn leader_glow(
        &mut self,
        frame: &mut Frame<'_>,
        bolts: &[GlowBolt],
        scale: u32,
    ) -> anyhow::Result<Option<gpu::ImageHandle>> {
        let glowed = self.leader.record(frame, bolts, GlowTo::Kept(scale))?;
        Ok(self.drawn(glowed).then(|| self.leader.kept()).flatten())
    }

    fn drawn(&mut self, glowed: Glowed) -> bool {
        if let Glowed::LeftOut(why) = glowed {
            self.glow_left_out += 1;
            if self.glow_left_out == 1 {
                note(format_args!(
                    "storm: the glow is left out of this frame, and of later ones like it: {why}"
                ));
            }
            return false;
        }
        true
    }

    /// The glow kept by the last frame, for the march to lay by depth.
    pub fn kept_glow(&self) -> Option<gpu::ImageHandle> {
        self.glow.kept()
    }
}
