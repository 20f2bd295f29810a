//! How much detail a frame is drawn with: full on GPUs; reduced on CPU
//! implementations such as lavapipe, where fragment shading is most of a frame
//! (docs/PERFORMANCE.md). At reduced detail the raster pass lights per vertex instead
//! of per fragment, and uploads a mesh's coarser tessellation where the scene gives
//! one (every small triangle costs a partly covered 4x4 block of fragments there).

use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Detail {
    #[default]
    Full,
    Reduced,
}

impl Detail {
    /// The default for a device: reduced on a CPU implementation, full otherwise.
    pub fn for_device(cpu: bool) -> Self {
        if cpu { Self::Reduced } else { Self::Full }
    }

    /// `full` or `reduced` (any case, surrounding spaces ignored); `None` otherwise.
    pub fn parse(value: &str) -> Option<Self> {
        match value.trim().to_ascii_lowercase().as_str() {
            "full" => Some(Self::Full),
            "reduced" => Some(Self::Reduced),
            _ => None,
        }
    }
}

impl fmt::Display for Detail {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Full => "full",
            Self::Reduced => "reduced",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpu_devices_default_to_reduced_detail() {
        assert_eq!(Detail::for_device(true), Detail::Reduced);
        assert_eq!(Detail::for_device(false), Detail::Full);
    }

    #[test]
    fn parses_both_names_and_nothing_else() {
        assert_eq!(Detail::parse(" Full "), Some(Detail::Full));
        assert_eq!(Detail::parse("reduced"), Some(Detail::Reduced));
        for bad in ["", "low", "1"] {
            assert_eq!(Detail::parse(bad), None);
        }
        for detail in [Detail::Full, Detail::Reduced] {
            assert_eq!(Detail::parse(&detail.to_string()), Some(detail));
        }
    }
}
