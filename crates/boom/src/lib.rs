//! `boom`: the oil-boom domain of boomsph, independent of case files and terminals. Skirt
//! geometries A-E of the founding paper's Table 1 and custom ones, and the boom's outline,
//! particles and mass ([`skirt`]); the oil slick's settings and the volume law for retention
//! lengths ([`slick`]); the containment metrics on particle sets: retention length, thickness,
//! escaped oil ([`metrics`]). Units are SI; x is horizontal (the boom is towed toward -x) and z
//! vertical.

#![warn(missing_docs)]

pub mod metrics;
pub mod skirt;
pub mod slick;
