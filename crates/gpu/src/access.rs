use ash::vk;

/// What a buffer (or memory in general) is about to be used for. As with
/// [`crate::ImageUse`], a barrier is written as a change from one use to the next and
/// the stages and access masks follow from the pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Access {
    /// Written by the host through a mapping (made visible at submit).
    HostWrite,
    /// Read by the host after the frame's fence.
    HostRead,
    TransferRead,
    TransferWrite,
    VertexInput,
    IndexInput,
    IndirectRead,
    UniformRead,
    ComputeRead,
    ComputeWrite,
    FragmentRead,
}

impl Access {
    pub(crate) fn scope(self) -> (vk::PipelineStageFlags2, vk::AccessFlags2) {
        use vk::AccessFlags2 as A;
        use vk::PipelineStageFlags2 as S;
        match self {
            Self::HostWrite => (S::HOST, A::HOST_WRITE),
            Self::HostRead => (S::HOST, A::HOST_READ),
            Self::TransferRead => (S::COPY, A::TRANSFER_READ),
            Self::TransferWrite => (S::COPY, A::TRANSFER_WRITE),
            Self::VertexInput => (S::VERTEX_ATTRIBUTE_INPUT, A::VERTEX_ATTRIBUTE_READ),
            Self::IndexInput => (S::INDEX_INPUT, A::INDEX_READ),
            Self::IndirectRead => (S::DRAW_INDIRECT, A::INDIRECT_COMMAND_READ),
            Self::UniformRead => (
                S::VERTEX_SHADER | S::FRAGMENT_SHADER | S::COMPUTE_SHADER,
                A::UNIFORM_READ,
            ),
            Self::ComputeRead => (S::COMPUTE_SHADER, A::SHADER_STORAGE_READ),
            Self::ComputeWrite => (
                S::COMPUTE_SHADER,
                A::SHADER_STORAGE_READ | A::SHADER_STORAGE_WRITE,
            ),
            Self::FragmentRead => (S::FRAGMENT_SHADER, A::SHADER_STORAGE_READ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_carry_write_access() {
        for access in [
            Access::HostWrite,
            Access::TransferWrite,
            Access::ComputeWrite,
        ] {
            let (_, mask) = access.scope();
            assert!(
                mask.intersects(
                    vk::AccessFlags2::HOST_WRITE
                        | vk::AccessFlags2::TRANSFER_WRITE
                        | vk::AccessFlags2::SHADER_STORAGE_WRITE
                ),
                "{access:?}"
            );
        }
    }
}
