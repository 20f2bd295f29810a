//! The clouds' density baked on the GPU (`shaders/field_bake.comp`): the balls binned
//! by the grid's bricks on the CPU (`clouds::volume::FieldBins`, so each voxel sums
//! only the balls near it), a dispatch over the voxels asked for, and their densities
//! read back for the depth towards the sun and the lights baked from them. It runs
//! wherever it is called, on a thread of its own too: each bake is one submission it
//! waits for. `clouds::volume::Volume::densities` is its reference.

use std::sync::Arc;

use clouds::Cloud;
use clouds::FieldFunction;
use clouds::volume::{FieldBins, Grid, VolumeParams, VoxelBox};
use gpu::{
    Access, Buffer, ComputePass, ComputePipeline, Device, FrameBuffer, MemoryLocation, Resource,
    ShaderModule, vk,
};

use super::interface::field_bake::{
    BINDINGS, FIELD_BRICK, FIELD_TILE, FieldBall, FieldParams, binding,
};
use super::shaders;

/// The field bake's pipeline and buffers, kept from one bake to the next.
pub struct FieldBake {
    device: Arc<Device>,
    pass: ComputePass,
    pipeline: ComputePipeline,
    params: FrameBuffer<FieldParams>,
    balls: FrameBuffer<FieldBall>,
    offsets: FrameBuffer<u32>,
    indices: FrameBuffer<u32>,
    density: Option<Buffer>,
}

fn function_index(f: FieldFunction) -> u32 {
    match f {
        FieldFunction::InverseSquare => 0,
        FieldFunction::Wyvill => 1,
        FieldFunction::ModifiedWyvill => 2,
    }
}

impl FieldBake {
    pub fn new(device: &Arc<Device>) -> gpu::Result<Self> {
        let pass = ComputePass::new(device, BINDINGS, 1, 0)?;
        let pipeline = pass.pipeline(&ShaderModule::new(device, shaders::FIELD_BAKE_COMP)?, &[])?;
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        Ok(Self {
            device: device.clone(),
            pass,
            pipeline,
            params: FrameBuffer::new(
                device,
                "field params",
                vk::BufferUsageFlags::UNIFORM_BUFFER,
                1,
            ),
            balls: FrameBuffer::new(device, "field balls", storage, 64),
            offsets: FrameBuffer::new(device, "field brick offsets", storage, 64),
            indices: FrameBuffer::new(device, "field brick balls", storage, 64),
            density: None,
        })
    }

    /// The density at the centre of each voxel of `voxels` of `grid` (x fastest), of
    /// `clouds` as `params` erodes them: a bake of z slabs that each fit one storage
    /// descriptor.
    pub fn densities(
        &mut self,
        clouds: &[Cloud],
        params: &VolumeParams,
        grid: &Grid,
        voxels: VoxelBox,
    ) -> anyhow::Result<Vec<f32>> {
        debug_assert_eq!(FIELD_BRICK, clouds::volume::BRICK);
        let bins = FieldBins::new(clouds, grid, voxels);
        let balls: Vec<FieldBall> = bins
            .balls
            .iter()
            .map(|b| FieldBall {
                center: b.center.extend(b.support2).to_array(),
                cloud: [
                    b.cloud,
                    function_index(b.function),
                    b.threshold.to_bits(),
                    0,
                ],
            })
            .collect();
        let [w, h, d] = voxels.dims();
        let layer = u64::from(w) * u64::from(h) * 4;
        let range = u64::from(self.device.info().max_storage_buffer_range);
        let slab = (range / layer.max(1)).clamp(1, u64::from(d)) as u32;
        let mut out = Vec::with_capacity(voxels.len());
        let mut z = voxels.lo[2];
        while z < voxels.hi[2] {
            let depth = slab.min(voxels.hi[2] - z);
            let part = VoxelBox {
                lo: [voxels.lo[0], voxels.lo[1], z],
                hi: [voxels.hi[0], voxels.hi[1], z + depth],
            };
            out.extend(self.slab(&bins, &balls, params, grid, part)?);
            z += depth;
        }
        Ok(out)
    }

    fn slab(
        &mut self,
        bins: &FieldBins,
        balls: &[FieldBall],
        params: &VolumeParams,
        grid: &Grid,
        part: VoxelBox,
    ) -> anyhow::Result<Vec<f32>> {
        let count = part.len();
        let bytes = (count * 4) as u64;
        if self.density.as_ref().is_none_or(|b| b.size() < bytes) {
            self.density = Some(Buffer::new(
                &self.device,
                "field density",
                bytes,
                vk::BufferUsageFlags::STORAGE_BUFFER,
                MemoryLocation::GpuToCpu,
            )?);
        }
        let voxel = (grid.hi - grid.lo) / glam::UVec3::from(grid.dims).as_vec3();
        let uniforms = FieldParams {
            lo: grid.lo.extend(params.edge).to_array(),
            voxel: voxel.extend(0.0).to_array(),
            origin: [part.lo[0], part.lo[1], part.lo[2], balls.len() as u32],
            extent: {
                let [x, y, z] = part.dims();
                [x, y, z, 0]
            },
            bricks: [bins.bricks[0], bins.bricks[1], bins.bricks[2], 0],
        };
        let density = self.density.as_ref().expect("made above");
        self.pass.sets().write_all(
            0,
            &[
                (
                    binding::PARAMS,
                    Resource::Buffer(self.params.write(0, &[uniforms])?),
                ),
                (
                    binding::BALLS,
                    Resource::Buffer(self.balls.write(0, balls)?),
                ),
                (
                    binding::OFFSETS,
                    Resource::Buffer(self.offsets.write(0, &bins.offsets)?),
                ),
                (
                    binding::INDICES,
                    Resource::Buffer(self.indices.write(0, &bins.indices)?),
                ),
                (binding::DENSITY, Resource::Buffer(density)),
            ],
        )?;
        let groups = part.dims().map(|n| n.div_ceil(FIELD_TILE));
        self.device.immediate_submit(|r| {
            self.pass.dispatch(r, &self.pipeline, 0, &[], groups)?;
            r.memory_barrier(Access::ComputeWrite, Access::HostRead);
            Ok(())
        })?;
        let mapped = density
            .mapped()
            .ok_or_else(|| anyhow::anyhow!("the field's densities are not host-visible"))?;
        Ok(bytemuck::cast_slice::<u8, f32>(&mapped[..bytes as usize]).to_vec())
    }
}
