use ash::vk;

/// What an image is about to be used for. Barriers are derived from the pair
/// (previous use, next use), so callers never spell out stages and access masks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ImageUse {
    /// Contents may be discarded.
    Undefined,
    ColorAttachment,
    DepthAttachment,
    Present,
    CopySource,
    /// Written by a copy or a clear.
    CopyDestination,
    /// Storage image read and written by compute shaders.
    General,
    /// Storage image read and written by fragment shaders.
    FragmentStorage,
    /// Sampled (or read as a combined image-sampler) in fragment or compute shaders.
    ShaderRead,
    /// A depth image sampled by fragment or compute shaders (a pass after the raster
    /// pass that reads its depth).
    DepthShaderRead,
}

impl ImageUse {
    pub(crate) fn layout(self) -> vk::ImageLayout {
        match self {
            Self::Undefined => vk::ImageLayout::UNDEFINED,
            Self::ColorAttachment => vk::ImageLayout::COLOR_ATTACHMENT_OPTIMAL,
            Self::DepthAttachment => vk::ImageLayout::DEPTH_ATTACHMENT_OPTIMAL,
            Self::Present => vk::ImageLayout::PRESENT_SRC_KHR,
            Self::CopySource => vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
            Self::CopyDestination => vk::ImageLayout::TRANSFER_DST_OPTIMAL,
            Self::General | Self::FragmentStorage => vk::ImageLayout::GENERAL,
            Self::ShaderRead => vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
            Self::DepthShaderRead => vk::ImageLayout::DEPTH_READ_ONLY_OPTIMAL,
        }
    }

    /// The stages and accesses that touch the image in this use.
    pub(crate) fn scope(self) -> (vk::PipelineStageFlags2, vk::AccessFlags2) {
        use vk::AccessFlags2 as A;
        use vk::PipelineStageFlags2 as S;
        match self {
            // Waiting on the colour output stage chains to the acquire semaphore's
            // wait stage and to any earlier frame that used the same attachment.
            Self::Undefined => (
                S::COLOR_ATTACHMENT_OUTPUT | S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::COLOR_ATTACHMENT_WRITE | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ),
            Self::ColorAttachment => (
                S::COLOR_ATTACHMENT_OUTPUT,
                A::COLOR_ATTACHMENT_READ | A::COLOR_ATTACHMENT_WRITE,
            ),
            Self::DepthAttachment => (
                S::EARLY_FRAGMENT_TESTS | S::LATE_FRAGMENT_TESTS,
                A::DEPTH_STENCIL_ATTACHMENT_READ | A::DEPTH_STENCIL_ATTACHMENT_WRITE,
            ),
            Self::Present => (S::NONE, A::NONE),
            Self::CopySource => (S::COPY, A::TRANSFER_READ),
            Self::CopyDestination => (S::COPY | S::CLEAR, A::TRANSFER_WRITE),
            Self::General => (
                S::COMPUTE_SHADER,
                A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE,
            ),
            Self::FragmentStorage => (
                S::FRAGMENT_SHADER,
                A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE,
            ),
            Self::ShaderRead | Self::DepthShaderRead => (
                S::FRAGMENT_SHADER | S::COMPUTE_SHADER,
                A::SHADER_SAMPLED_READ,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_use_differs_in_layout_or_scope() {
        let uses = [
            ImageUse::Undefined,
            ImageUse::ColorAttachment,
            ImageUse::DepthAttachment,
            ImageUse::Present,
            ImageUse::CopySource,
            ImageUse::CopyDestination,
            ImageUse::General,
            ImageUse::FragmentStorage,
            ImageUse::ShaderRead,
            ImageUse::DepthShaderRead,
        ];
        let distinct: std::collections::HashSet<_> =
            uses.iter().map(|u| (u.layout(), u.scope())).collect();
        assert_eq!(distinct.len(), uses.len());
    }

    #[test]
    fn fragment_storage_is_read_and_written_by_fragment_shaders() {
        let (stage, access) = ImageUse::FragmentStorage.scope();
        assert_eq!(stage, vk::PipelineStageFlags2::FRAGMENT_SHADER);
        assert!(access.contains(vk::AccessFlags2::SHADER_STORAGE_WRITE));
        assert_eq!(ImageUse::FragmentStorage.layout(), vk::ImageLayout::GENERAL);
    }

    #[test]
    fn writes_carry_write_access() {
        assert!(
            ImageUse::ColorAttachment
                .scope()
                .1
                .contains(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE)
        );
        assert!(
            ImageUse::CopyDestination
                .scope()
                .1
                .contains(vk::AccessFlags2::TRANSFER_WRITE)
        );
    }
}
