//! `sph`: a 2D weakly-compressible SPH solver (Wendland kernel, Tait EOS, Symplectic Position
//! Verlet, delta-SPH, laminar + SPS viscosity, Newtonian and HBP phases, DBC and mDBC walls).
//!
//! The library knows nothing of files or terminals: callers build [`particles::Particles`] and a
//! [`solver::SolverConfig`], step a [`solver::Solver`], and read probes from [`probes`].
//! Units are SI throughout; x is horizontal and z (the second component) vertical.

#![warn(missing_docs)]

pub mod bodies;
pub mod boundary;
pub mod eos;
pub mod forces;
pub mod integrate;
pub mod interaction;
pub mod kernel;
pub mod math;
pub mod neighbors;
pub mod particles;
pub mod probes;
pub mod relax;
pub mod rheology;
pub mod shifting;
pub mod solver;
pub mod waves;
