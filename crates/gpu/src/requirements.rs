//! What a program needs from the device, as wgpu's `required_features` and
//! `required_limits`: one table of optional features, each read from the device's
//! queried feature structs and switched on in the structs that create the device by
//! the same accessor (wgpu-hal's `PhysicalDeviceFeatures`), and minimum limits. What
//! every program needs (Vulkan 1.3 with dynamic rendering, synchronization2,
//! maintenance4, timeline semaphores, host query reset) is always checked and
//! enabled; the rest only when a program asks.

use ash::vk;

/// An optional device feature.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Feature {
    /// Line and point polygon modes (wireframe views).
    FillModeNonSolid,
    /// Fragment shaders that write storage images and buffers.
    FragmentStoresAndAtomics,
    /// Subgroup basic and vote operations in compute shaders (raytrace's tiles).
    ComputeSubgroupVote,
}

impl Feature {
    pub const ALL: [Feature; 3] = [
        Feature::FillModeNonSolid,
        Feature::FragmentStoresAndAtomics,
        Feature::ComputeSubgroupVote,
    ];

    /// Its name in the Vulkan specification.
    pub fn name(self) -> &'static str {
        match self {
            Feature::FillModeNonSolid => "fillModeNonSolid",
            Feature::FragmentStoresAndAtomics => "fragmentStoresAndAtomics",
            Feature::ComputeSubgroupVote => "subgroup basic and vote operations in compute",
        }
    }

    fn bit(self) -> u32 {
        1 << self as u32
    }

    /// The switch in the feature structs, where it is one (subgroup operations are
    /// properties: offered or not, nothing to enable).
    pub(crate) fn switch(self, chain: &mut FeatureChain) -> Option<&mut vk::Bool32> {
        match self {
            Feature::FillModeNonSolid => Some(&mut chain.core.fill_mode_non_solid),
            Feature::FragmentStoresAndAtomics => Some(&mut chain.core.fragment_stores_and_atomics),
            Feature::ComputeSubgroupVote => None,
        }
    }
}

/// A set of features.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Features(u32);

impl Features {
    pub const NONE: Features = Features(0);

    pub const fn of(features: &[Feature]) -> Features {
        let mut bits = 0;
        let mut i = 0;
        while i < features.len() {
            bits |= 1 << features[i] as u32;
            i += 1;
        }
        Features(bits)
    }

    pub const fn union(self, other: Features) -> Features {
        Features(self.0 | other.0)
    }

    pub fn contains(self, feature: Feature) -> bool {
        self.0 & feature.bit() != 0
    }

    pub fn iter(self) -> impl Iterator<Item = Feature> {
        Feature::ALL.into_iter().filter(move |f| self.contains(*f))
    }
}

/// Minimum limits; zero asks for nothing beyond Vulkan's own minimums.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Limits {
    pub max_compute_shared_memory: u32,
    pub max_compute_workgroup_invocations: u32,
    pub max_push_constants_size: u32,
    pub max_storage_buffer_range: u32,
}

impl Limits {
    pub const NONE: Limits = Limits {
        max_compute_shared_memory: 0,
        max_compute_workgroup_invocations: 0,
        max_push_constants_size: 0,
        max_storage_buffer_range: 0,
    };

    /// The larger of each limit.
    pub const fn max(self, o: Limits) -> Limits {
        const fn m(a: u32, b: u32) -> u32 {
            if a > b { a } else { b }
        }
        Limits {
            max_compute_shared_memory: m(
                self.max_compute_shared_memory,
                o.max_compute_shared_memory,
            ),
            max_compute_workgroup_invocations: m(
                self.max_compute_workgroup_invocations,
                o.max_compute_workgroup_invocations,
            ),
            max_push_constants_size: m(self.max_push_constants_size, o.max_push_constants_size),
            max_storage_buffer_range: m(self.max_storage_buffer_range, o.max_storage_buffer_range),
        }
    }

    fn named(&self) -> [(&'static str, u32); 4] {
        [
            ("maxComputeSharedMemorySize", self.max_compute_shared_memory),
            (
                "maxComputeWorkGroupInvocations",
                self.max_compute_workgroup_invocations,
            ),
            ("maxPushConstantsSize", self.max_push_constants_size),
            ("maxStorageBufferRange", self.max_storage_buffer_range),
        ]
    }
}

/// What a program (or a pass) needs beyond the base.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Requirements {
    pub features: Features,
    pub limits: Limits,
}

impl Requirements {
    pub const NONE: Requirements = Requirements {
        features: Features::NONE,
        limits: Limits::NONE,
    };

    /// Both sets of needs: passes combine into a program's.
    pub const fn and(self, other: Requirements) -> Requirements {
        Requirements {
            features: self.features.union(other.features),
            limits: self.limits.max(other.limits),
        }
    }

    /// Every base feature, optional feature and limit that `offer` lacks, by name.
    pub fn missing(&self, offer: &Offer) -> Vec<String> {
        let mut missing: Vec<String> = offer.base_missing.iter().map(|s| s.to_string()).collect();
        missing.extend(
            self.features
                .iter()
                .filter(|f| !offer.features.contains(*f))
                .map(|f| f.name().to_string()),
        );
        for ((name, wanted), (_, has)) in self.limits.named().into_iter().zip(offer.limits.named())
        {
            if wanted > has {
                missing.push(format!("{name} of at least {wanted} (it has {has})"));
            }
        }
        missing
    }
}

/// What a device offers, as `Requirements::missing` reads it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Offer {
    /// The base features it lacks (each disqualifies it for every program).
    pub base_missing: Vec<&'static str>,
    pub features: Features,
    pub limits: Limits,
}

/// The feature structs of Vulkan 1.0, 1.2 and 1.3, filled by a query or set to enable.
#[derive(Default)]
pub(crate) struct FeatureChain {
    pub core: vk::PhysicalDeviceFeatures,
    pub v12: vk::PhysicalDeviceVulkan12Features<'static>,
    pub v13: vk::PhysicalDeviceVulkan13Features<'static>,
}

/// The base: the switch and name of every feature each program needs.
type BaseSwitch = fn(&mut FeatureChain) -> &mut vk::Bool32;
const BASE: [(&str, BaseSwitch); 5] = [
    ("dynamicRendering", |c| &mut c.v13.dynamic_rendering),
    ("synchronization2", |c| &mut c.v13.synchronization2),
    ("maintenance4", |c| &mut c.v13.maintenance4),
    ("hostQueryReset", |c| &mut c.v12.host_query_reset),
    ("timelineSemaphore", |c| &mut c.v12.timeline_semaphore),
];

impl FeatureChain {
    /// The structs that enable the base and `features`.
    pub(crate) fn enabling(features: Features) -> Self {
        let mut chain = Self::default();
        for (_, switch) in BASE {
            *switch(&mut chain) = vk::TRUE;
        }
        for feature in features.iter() {
            if let Some(switch) = feature.switch(&mut chain) {
                *switch = vk::TRUE;
            }
        }
        chain
    }

    /// The base features this queried chain lacks, and the optional ones it offers
    /// (subgroup operations are added from the device's properties by the caller).
    pub(crate) fn offered(&mut self) -> (Vec<&'static str>, Features) {
        let base_missing = BASE
            .iter()
            .filter(|(_, switch)| *switch(self) == vk::FALSE)
            .map(|(name, _)| *name)
            .collect();
        let mut features = Features::NONE;
        for feature in Feature::ALL {
            if feature.switch(self).is_some_and(|s| *s == vk::TRUE) {
                features = features.union(Features::of(&[feature]));
            }
        }
        (base_missing, features)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lavapipe_like() -> Offer {
        Offer {
            base_missing: Vec::new(),
            features: Features::of(&[Feature::FillModeNonSolid]),
            limits: Limits {
                max_compute_shared_memory: 32768,
                max_compute_workgroup_invocations: 1024,
                max_push_constants_size: 128,
                max_storage_buffer_range: 1 << 27,
            },
        }
    }

    #[test]
    fn a_program_that_needs_nothing_optional_runs_without_subgroups() {
        let raster = Requirements {
            features: Features::of(&[Feature::FillModeNonSolid]),
            limits: Limits::NONE,
        };
        assert!(raster.missing(&lavapipe_like()).is_empty());
    }

    #[test]
    fn every_missing_feature_and_limit_is_named() {
        let needs = Requirements {
            features: Features::of(&[
                Feature::ComputeSubgroupVote,
                Feature::FragmentStoresAndAtomics,
            ]),
            limits: Limits {
                max_compute_shared_memory: 65536,
                ..Limits::NONE
            },
        };
        let mut offer = lavapipe_like();
        offer.base_missing.push("timelineSemaphore");
        assert_eq!(
            needs.missing(&offer),
            [
                "timelineSemaphore",
                "fragmentStoresAndAtomics",
                "subgroup basic and vote operations in compute",
                "maxComputeSharedMemorySize of at least 65536 (it has 32768)",
            ]
        );
    }

    #[test]
    fn requirements_combine() {
        let a = Requirements {
            features: Features::of(&[Feature::FillModeNonSolid]),
            limits: Limits {
                max_push_constants_size: 64,
                ..Limits::NONE
            },
        };
        let b = Requirements {
            features: Features::of(&[Feature::ComputeSubgroupVote]),
            limits: Limits {
                max_push_constants_size: 128,
                ..Limits::NONE
            },
        };
        let both = a.and(b);
        assert!(both.features.contains(Feature::FillModeNonSolid));
        assert!(both.features.contains(Feature::ComputeSubgroupVote));
        assert_eq!(both.limits.max_push_constants_size, 128);
    }

    #[test]
    fn one_accessor_queries_and_enables() {
        let mut chain = FeatureChain::enabling(Features::of(&[Feature::FillModeNonSolid]));
        let (base_missing, offered) = chain.offered();
        assert!(base_missing.is_empty(), "the base is always enabled");
        assert_eq!(offered, Features::of(&[Feature::FillModeNonSolid]));
    }
}
