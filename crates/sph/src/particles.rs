//! Struct-of-arrays particle storage.
//!
//! Boundary particles (fixed walls and the particles of rigid bodies) occupy indices `0..n_bound`,
//! fluid particles `n_bound..len()`. Each block is kept in cell order by the neighbour search;
//! `id` remembers every particle's original index so that outputs can be matched over time.

use crate::math::{Real, SymTensor, Vector};

/// What a particle is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Kind {
    /// A fluid particle, moved by the equations of motion.
    Fluid = 0,
    /// A fixed wall particle (dynamic boundary particle).
    Wall = 1,
    /// A boundary particle of a rigid body (moved with the body, see [`crate::bodies`]).
    Body = 2,
}

impl Kind {
    /// Small integer code written to output files (0 fluid, 1 wall, 2 body).
    pub fn code(self) -> u8 {
        self as u8
    }
}

/// Particle arrays. All per-particle vectors have the same length.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Particles {
    /// Number of boundary particles; they come first.
    pub n_bound: usize,
    /// Position (m).
    pub pos: Vec<Vector>,
    /// Velocity (m/s).
    pub vel: Vec<Vector>,
    /// Density (kg/m^3).
    pub rho: Vec<Real>,
    /// Mass (kg per metre of depth in 2D).
    pub mass: Vec<Real>,
    /// Phase index into the solver's phase table.
    pub phase: Vec<u8>,
    /// What the particle is.
    pub kind: Vec<Kind>,
    /// Original index, stable across reordering.
    pub id: Vec<u32>,
    /// For the boundary block only (length `n_bound`): the vector from the particle to its ghost
    /// node, the mirror image of the particle across the wall face into the fluid (m); used by
    /// mDBC.
    pub ghost: Vec<Vector>,
    /// For the boundary block only (length `n_bound`): index of the wall or body each particle
    /// belongs to (the order of the case's geometry).
    pub object: Vec<u16>,
    /// Sub-particle-scale stress over density squared, tau/rho^2 (m^2/s^2 per kg/m^3), carried
    /// from one force evaluation to the next (Dalrymple and Rogers 2006, as in DualSPHysics).
    pub sps_tau: Vec<SymTensor>,
    /// Kinematic viscosity of the laminar term (m^2/s): the phase's nu, or for a non-Newtonian
    /// phase the apparent viscosity at the shear rate of the previous force evaluation. The
    /// solver sets it at the start of a run.
    pub nu: Vec<Real>,
}

/// One particle's initial data, used to build [`Particles`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleInit {
    /// Position (m).
    pub pos: Vector,
    /// Velocity (m/s).
    pub vel: Vector,
    /// Density (kg/m^3).
    pub rho: Real,
    /// Mass (kg/m).
    pub mass: Real,
    /// Phase index.
    pub phase: u8,
    /// Kind.
    pub kind: Kind,
    /// Offset to the ghost node (m); ignored for fluid.
    pub ghost: Vector,
    /// Wall or body index; ignored for fluid ([`NO_OBJECT`] by convention).
    pub object: u16,
}

/// The `object` of a fluid particle.
pub const NO_OBJECT: u16 = u16::MAX;

impl Particles {
    /// Builds the arrays from boundary and fluid particles; ids are assigned boundary first.
    pub fn new(bound: &[ParticleInit], fluid: &[ParticleInit]) -> Self {
        let mut p = Particles {
            n_bound: bound.len(),
            ..Default::default()
        };
        for (i, q) in bound.iter().chain(fluid.iter()).enumerate() {
            p.pos.push(q.pos);
            p.vel.push(q.vel);
            p.rho.push(q.rho);
            p.mass.push(q.mass);
            p.phase.push(q.phase);
            p.kind.push(q.kind);
            p.id.push(i as u32);
            if q.kind != Kind::Fluid {
                p.ghost.push(q.ghost);
                p.object.push(q.object);
            }
            p.sps_tau.push(SymTensor::ZERO);
            p.nu.push(0.0);
        }
        p
    }

    /// Total number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Number of fluid particles.
    pub fn n_fluid(&self) -> usize {
        self.len() - self.n_bound
    }

    /// Index range of the fluid particles.
    pub fn fluid_range(&self) -> std::ops::Range<usize> {
        self.n_bound..self.len()
    }

    /// Reorders every array so that new index `i` holds old index `perm[i]`. `perm` must be a
    /// permutation that keeps the boundary block first. `scratch` avoids allocation.
    pub fn permute(&mut self, perm: &[u32], scratch: &mut PermuteScratch) {
        debug_assert_eq!(perm.len(), self.len());
        permute_vec(&mut self.pos, perm, &mut scratch.v);
        permute_vec(&mut self.vel, perm, &mut scratch.v);
        permute_vec(&mut self.rho, perm, &mut scratch.r);
        permute_vec(&mut self.mass, perm, &mut scratch.r);
        permute_vec(&mut self.phase, perm, &mut scratch.u8s);
        permute_vec(&mut self.kind, perm, &mut scratch.kinds);
        permute_vec(&mut self.id, perm, &mut scratch.u32s);
        let nb = self.n_bound;
        permute_vec(&mut self.ghost, &perm[..nb], &mut scratch.v);
        permute_vec(&mut self.object, &perm[..nb], &mut scratch.u16s);
        permute_vec(&mut self.sps_tau, perm, &mut scratch.t);
        permute_vec(&mut self.nu, perm, &mut scratch.r);
    }
}

/// Reusable buffers for [`Particles::permute`].
#[derive(Default, Debug, Clone)]
pub struct PermuteScratch {
    v: Vec<Vector>,
    r: Vec<Real>,
    u8s: Vec<u8>,
    kinds: Vec<Kind>,
    u32s: Vec<u32>,
    u16s: Vec<u16>,
    t: Vec<SymTensor>,
}

/// Gathers `data` by `perm` through `buf`, then swaps the two.
pub fn permute_vec<T: Copy + Send + Sync>(data: &mut Vec<T>, perm: &[u32], buf: &mut Vec<T>) {
    use rayon::prelude::*;
    buf.clear();
    buf.reserve(data.len());
    let src = &*data;
    perm.par_iter()
        .map(|&i| src[i as usize])
        .collect_into_vec(buf);
    std::mem::swap(data, buf);
}
