//! The render mode's bakes (the medium, then the bolts' and the ground's light) as a
//! value: what they are made from, taken from the world when something is out of
//! date, and what they made. The medium's densities come from a `Densities`: the
//! GPU's field bake (`render::FieldBake`) in the program, the CPU reference in tests
//! without a device. Headless frames bake on the frame thread, so that every frame
//! shows its edits; a window bakes on a thread of its own (`Baking`) and keeps
//! drawing the last bake until the new one lands.

use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use clouds::Cloud;
use clouds::volume::{
    Baked, BoltLight, Emitter, Grid, GroundMap, LIGHT_VOXELS, Volume, VolumeParams, VoxelBox,
};
use glam::Vec3;

use crate::render::field_bake::FieldBake;

/// Where a bake's densities come from: the density of `clouds` at the centre of each
/// voxel of `voxels` of `grid` (x fastest), as `params` erodes them.
pub trait Densities: Send {
    fn densities(
        &mut self,
        clouds: &[Cloud],
        params: &VolumeParams,
        grid: &Grid,
        voxels: VoxelBox,
    ) -> anyhow::Result<Vec<f32>>;
}

impl Densities for FieldBake {
    fn densities(
        &mut self,
        clouds: &[Cloud],
        params: &VolumeParams,
        grid: &Grid,
        voxels: VoxelBox,
    ) -> anyhow::Result<Vec<f32>> {
        FieldBake::densities(self, clouds, params, grid, voxels)
    }
}

/// The CPU reference's densities (`Volume::densities`), for tests without a device.
#[cfg(test)]
pub struct CpuDensities;

#[cfg(test)]
impl Densities for CpuDensities {
    fn densities(
        &mut self,
        clouds: &[Cloud],
        params: &VolumeParams,
        grid: &Grid,
        voxels: VoxelBox,
    ) -> anyhow::Result<Vec<f32>> {
        Ok(Volume::new(clouds, *params).densities(grid, voxels))
    }
}

/// A `Densities` a bake's thread and the frame thread share.
pub type SharedDensities = Arc<Mutex<dyn Densities>>;

/// What of the medium's bake an edit left out of date.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stale {
    No,
    /// The field changed only within this box.
    Within(Vec3, Vec3),
    All,
}

impl Stale {
    /// Both `self` and `other`.
    pub fn and(self, other: Stale) -> Stale {
        match (self, other) {
            (Stale::All, _) | (_, Stale::All) => Stale::All,
            (Stale::No, s) | (s, Stale::No) => s,
            (Stale::Within(a, b), Stale::Within(c, d)) => Stale::Within(a.min(c), b.max(d)),
        }
    }
}

/// What a bake is made from (owned, so that it can run on a thread of its own).
pub struct Inputs {
    pub clouds: Vec<Cloud>,
    pub params: VolumeParams,
    pub voxels: u32,
    /// The medium: kept (`No`), re-baked within a box from `previous`, or whole.
    pub medium: Stale,
    pub previous: Option<Arc<Baked>>,
    /// The bolts, and the ground's height: their light and the ground's are made
    /// again by every bake (after the medium or the bolts changed, or the look).
    pub emitters: Vec<Emitter>,
    pub ground: f32,
}

/// What a bake made: a new medium when it was made again (`None` inside: no
/// clouds), and the lighting of the medium it has (`None`: no clouds).
pub struct Outputs {
    pub medium: Option<Option<Arc<Baked>>>,
    pub lighting: Option<(BoltLight, GroundMap)>,
}

/// Runs the bakes `inputs` asks for, the medium's densities from `source`.
pub fn run(inputs: Inputs, source: &mut dyn Densities) -> anyhow::Result<Outputs> {
    let volume = Volume::new(&inputs.clouds, inputs.params);
    let densities = |grid: &Grid, voxels: VoxelBox| {
        source.densities(&inputs.clouds, &inputs.params, grid, voxels)
    };
    let medium = match (inputs.medium, &inputs.previous) {
        (Stale::No, _) => None,
        (Stale::Within(lo, hi), Some(previous)) => Some(
            volume
                .rebake_by(previous, (lo, hi), inputs.voxels, densities)?
                .map(Arc::new),
        ),
        _ => Some(volume.bake_by(inputs.voxels, densities)?.map(Arc::new)),
    };
    let baked = medium.clone().unwrap_or(inputs.previous);
    let lighting = baked.map(|b| {
        (
            b.bolt_light(&inputs.params, &inputs.emitters, LIGHT_VOXELS),
            b.ground(&inputs.params, &inputs.emitters, inputs.ground),
        )
    });
    Ok(Outputs { medium, lighting })
}

/// A bake on a thread of its own.
pub struct Baking(JoinHandle<anyhow::Result<Outputs>>);

impl Baking {
    pub fn start(inputs: Inputs, source: SharedDensities) -> Self {
        Self(std::thread::spawn(move || {
            let mut source = source.lock().unwrap_or_else(|p| p.into_inner());
            run(inputs, &mut *source)
        }))
    }

    /// The outputs once the bake is done (`Err` gives the bake back if it is not),
    /// or why it made nothing (an error, or a panic).
    pub fn finished(self) -> Result<anyhow::Result<Outputs>, Self> {
        if !self.0.is_finished() {
            return Err(self);
        }
        Ok(self
            .0
            .join()
            .unwrap_or_else(|_| Err(anyhow::anyhow!("the bake's thread panicked"))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs() -> Inputs {
        let cloud = crate::programs::storm::default_cloud(0);
        Inputs {
            clouds: vec![cloud],
            params: VolumeParams::default(),
            voxels: 24,
            medium: Stale::All,
            previous: None,
            emitters: vec![Emitter::point(Vec3::ZERO, Vec3::ONE)],
            ground: -5.0,
        }
    }

    #[test]
    fn a_bake_on_its_own_thread_makes_what_one_here_makes() {
        let here = run(inputs(), &mut CpuDensities).unwrap();
        let mut baking = Baking::start(inputs(), Arc::new(Mutex::new(CpuDensities)));
        let there = loop {
            match baking.finished() {
                Ok(outputs) => break outputs.expect("no error"),
                Err(running) => {
                    baking = running;
                    std::thread::sleep(std::time::Duration::from_millis(5));
                }
            }
        };
        assert!(here.medium.as_ref().unwrap().is_some());
        assert_eq!(here.medium, there.medium);
        assert_eq!(here.lighting, there.lighting);
    }

    #[test]
    fn stale_boxes_join() {
        let a = Stale::Within(Vec3::ZERO, Vec3::ONE);
        let b = Stale::Within(Vec3::splat(-1.0), Vec3::splat(0.5));
        assert_eq!(a.and(b), Stale::Within(Vec3::splat(-1.0), Vec3::ONE));
        assert_eq!(a.and(Stale::No), a);
        assert_eq!(Stale::No.and(Stale::All), Stale::All);
    }
}
