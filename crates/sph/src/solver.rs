//! One time step of the SPH pipeline, stage by stage, with per-stage timers.
//!
//! Stages of every force evaluation: sort particles into cells (neighbours), pressures from the
//! equation of state, one gather loop over neighbours per particle that sums every term of the
//! momentum and continuity equations (forces), then the SPS stresses for the next evaluation. The
//! Symplectic integrator calls it twice per step.

use crate::bodies::{BodyDef, BodyState, DampingZone, Dof, Load, Motion};
use crate::boundary::normals::Surface;
use crate::boundary::{dbc, mdbc, Slip, WallModel};
use crate::eos::Phase;
use crate::forces::{sps, DensityDiffusion, Viscosity};
use crate::integrate::{self, corrector_density, StepLimits, TimeStepControl};
use crate::interaction::{self, Context, Packed, PhaseConst, Rates};
use crate::kernel::Wendland;
use crate::math::{Aabb, Real, SymTensor, Vector};
use crate::neighbors::CellList;
use crate::particles::{permute_vec, Particles};
use crate::rheology;
use crate::shifting::{self, Shifting};
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Extra width of a cell beyond the kernel support 2h, on each side, in units of h: the largest
/// displacement for which the predictor's sort stays valid at the corrector.
pub const CELL_SKIN: Real = 0.025;

/// Cells scanned on each side of a particle's cell by the neighbour search: cells of side
/// h (1 + CELL_SKIN), a 5x5 neighbourhood (see [`crate::neighbors`]).
pub const CELL_REACH: usize = 2;

/// [`context`] from a solver's fields, borrowing each field on its own (so that others stay free).
macro_rules! solver_context {
    ($s:expr) => {
        context(
            &$s.config,
            &$s.packed,
            &$s.cells,
            $s.kernel.h,
            &$s.phase_const,
            $s.non_newtonian,
        )
    };
}

/// Fills `out` with `f(i)` for every fluid particle, i = `nb`..`n`, in parallel: the per-particle
/// neighbour passes that shifting and XSPH run beside the force loop.
fn per_fluid<T: Send>(nb: usize, n: usize, out: &mut Vec<T>, f: impl Fn(usize) -> T + Sync + Send) {
    (nb..n)
        .into_par_iter()
        .with_min_len(256)
        .map(f)
        .collect_into_vec(out);
}

/// How close (in dp) a body particle may come to a fixed wall face: 1.5 dp leaves one particle
/// spacing between the body's face (dp/2 outside its particles) and the wall's, room for one row
/// of fluid particles at their natural spacing. Closer, the fluid trapped in the gap has nowhere
/// to go at this resolution: its density passes 1.3 rho0 and the run stops.
pub const CONTACT_CLEARANCE: Real = 1.5;

/// [`Solver::settle`]'s duration in velocity-damping time constants: motions decay by exp(-5)
/// in amplitude over it (a tenth of the duration each).
pub const SETTLE_TIME_CONSTANTS: Real = 10.0;

/// The part of [`Solver::settle`]'s duration at its end over which the loads on the held bodies
/// are averaged: motions have decayed by exp(-3.75) in amplitude when it starts.
pub const SETTLE_LOAD_WINDOW: Real = 0.25;

/// Everything the solver needs to know about the physics and numerics of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverConfig {
    /// Initial particle spacing dp (m).
    pub dp: Real,
    /// Smoothing length h (m).
    pub h: Real,
    /// Reference speed of sound c0 (m/s), one for all phases.
    pub c0: Real,
    /// Gravitational acceleration (m/s^2).
    pub gravity: Vector,
    /// Time-step control.
    pub time_step: TimeStepControl,
    /// First time step (s); numerics.md: h/c0.
    pub dt_initial: Real,
    /// Viscous model.
    pub viscosity: Viscosity,
    /// Density diffusion term.
    pub diffusion: DensityDiffusion,
    /// Particle shifting after each step.
    pub shifting: Shifting,
    /// XSPH coefficient epsilon (-): each fluid particle also moves by dt epsilon
    /// sum_b m_b / rho_ab (v_b - v_a) W_ab over its fluid neighbours (Monaghan 1989); 0 is off.
    pub xsph: Real,
    /// Wall model.
    pub walls: WallModel,
    /// mDBC only: dry wall particles take part in a fluid neighbour's P_a term only within
    /// mdbc::DRY_REACH, in proportion to the pair's relative speed, or once the fluid particle is
    /// compressed (mdbc::DRY_COMPRESSION; docs/physics.md, "Dry walls and the free-surface
    /// contact line"); false: as wet ones.
    pub dry_wall_rule: bool,
    /// Fluid phases; a particle's `phase` indexes this table. Walls use phase 0's rho0.
    pub phases: Vec<Phase>,
    /// Domain: a fluid particle leaving it stops the run (m).
    pub domain: Aabb,
    /// Periodic in x: a particle leaving through one side of the domain comes back through the
    /// other, and particles near one side see those near the other.
    pub periodic_x: bool,
    /// Allowed density range as a ratio of each phase's rho0: (min, max).
    pub density_ratio_limits: (Real, Real),
    /// Rigid bodies; body `b`'s particles carry `object` = `bodies[b].object`.
    pub bodies: Vec<BodyDef>,
    /// The faces of the fixed walls, which bodies cannot cross (m).
    pub contact_faces: Vec<Surface>,
    /// Damping zones for the fluid's velocity.
    pub damping: Vec<DampingZone>,
}

/// Wall-clock time spent in each stage (for `bench`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimers {
    /// Cell-list rebuild and particle reordering.
    pub neighbours: Duration,
    /// Equation of state, the neighbour loop, and the pass after it (SPS stresses, apparent
    /// viscosities, time-step limits).
    pub forces: Duration,
    /// Predictor and corrector updates.
    pub integrate: Duration,
    /// Stability checks after each step.
    pub checks: Duration,
}

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolverError {
    /// A particle left the domain.
    #[error("step {step}, t = {time:.6} s: particle {id} left the domain at ({x:.4}, {z:.4}) m (domain {domain})")]
    LeftDomain {
        /// Step number.
        step: u64,
        /// Physical time (s).
        time: Real,
        /// Particle id.
        id: u32,
        /// Position x (m).
        x: Real,
        /// Position z (m).
        z: Real,
        /// The domain, as text.
        domain: String,
    },
    /// A position, velocity or density is NaN or infinite.
    #[error("step {step}, t = {time:.6} s: particle {id} has a non-finite position, velocity or density (the run went unstable)")]
    NotFinite {
        /// Step number.
        step: u64,
        /// Physical time (s).
        time: Real,
        /// Particle id.
        id: u32,
    },
    /// A density left the allowed range.
    #[error("step {step}, t = {time:.6} s: particle {id} at ({x:.4}, {z:.4}) m has density {rho:.2} kg/m3, outside the allowed {min:.1}..{max:.1} kg/m3 (the run went unstable)")]
    DensityOutOfRange {
        /// Step number.
        step: u64,
        /// Physical time (s).
        time: Real,
        /// Particle id.
        id: u32,
        /// Position x (m).
        x: Real,
        /// Position z (m).
        z: Real,
        /// Its density (kg/m^3).
        rho: Real,
        /// Lower limit (kg/m^3).
        min: Real,
        /// Upper limit (kg/m^3).
        max: Real,
    },
    /// The variable time step fell under its floor.
    #[error("step {step}, t = {time:.6} s: the time step {dt:.3e} s fell under the floor {dt_min:.3e} s (the run went unstable)")]
    TimeStepTooSmall {
        /// Step number.
        step: u64,
        /// Physical time (s).
        time: Real,
        /// The time step (s).
        dt: Real,
        /// The floor (s).
        dt_min: Real,
    },
    /// A body's mass or inertia was set to a value it cannot have.
    #[error("body {body} (of {bodies}): a mass of {mass} kg/m and an inertia of {inertia} kg m^2/m are not allowed (both must be finite and positive)")]
    BodyMass {
        /// The body's index.
        body: usize,
        /// The number of bodies.
        bodies: usize,
        /// The mass asked for (kg/m).
        mass: Real,
        /// The inertia asked for (kg m^2/m).
        inertia: Real,
    },
}

/// What a caller must save to continue a run exactly: see [`Solver::state`].
#[derive(Clone, Debug, PartialEq)]
pub struct SolverState {
    /// Physical time (s).
    pub time: Real,
    /// Steps taken.
    pub step: u64,
    /// The time step the next step will use (s).
    pub dt_next: Real,
    /// Particle arrays, in their current order.
    pub particles: Particles,
    /// State of each rigid body, in the order of [`SolverConfig::bodies`].
    pub bodies: Vec<BodyState>,
}

/// The SPH solver: particles, neighbour search, and the integrator's state.
pub struct Solver {
    config: SolverConfig,
    kernel: Wendland,
    particles: Particles,
    cells: CellList,
    /// Physical time (s).
    time: Real,
    step: u64,
    dt_next: Real,
    last_dt: Real,
    rates: Vec<Rates>,
    packed: Packed,
    pos0: Vec<Vector>,
    vel0: Vec<Vector>,
    rho0: Vec<Real>,
    buf_v: Vec<Vector>,
    buf_r: Vec<Real>,
    phase_const: Vec<PhaseConst>,
    wall_state: Vec<mdbc::BoundaryState>,
    /// The walls' stresses from the fluid (tau/rho^2), reused between evaluations.
    wall_tau: Vec<SymTensor>,
    /// Shifting only: each fluid particle's (grad C, div r) at the corrector's half step.
    concentration: Vec<(Vector, Real)>,
    /// XSPH: each fluid particle's smoothed-velocity difference at the corrector's half step
    /// (m/s), for [`Self::xsph_move`].
    xsph_dv: Vec<Vector>,
    /// Some phase is non-Newtonian (and the viscosity laminar): viscosities follow the shear.
    non_newtonian: bool,
    /// Some phase has a yield stress: the yield part of its viscous stress enters the momentum
    /// equation as a stress tensor (with the SPS stress), and the walls get the fluid's stress.
    yield_form: bool,
    /// Body states now and at the start of the step.
    bodies: Vec<BodyState>,
    bodies0: Vec<BodyState>,
    /// Fluid load on each body from the last force evaluation (about its centre of mass).
    loads: Vec<Load>,
    /// For each object index, the body it is (if any).
    body_of_object: Vec<Option<usize>>,
    /// Which bodies' fluid loads are summed: those with a free DOF, and all of them (held)
    /// during [`Solver::settle`].
    loaded: Vec<bool>,
    timers: StageTimers,
}

impl Solver {
    /// A solver at t = 0 for these particles; every particle starts with its phase's viscosity at
    /// rest, and the first step is no longer than the viscous limit that gives.
    pub fn new(config: SolverConfig, mut particles: Particles) -> Result<Self, SolverError> {
        for (nu, ph) in particles.nu.iter_mut().zip(&particles.phase) {
            *nu = config.phases[*ph as usize].nu_at_rest();
        }
        let nu_max = particles.nu[particles.n_bound..]
            .iter()
            .fold(0.0, |a: Real, b| a.max(*b));
        let state = SolverState {
            time: 0.0,
            step: 0,
            dt_next: config
                .dt_initial
                .min(integrate::viscous_dt(config.h, nu_max))
                .min(config.time_step.dt_max),
            particles,
            bodies: config.bodies.iter().map(BodyDef::initial_state).collect(),
        };
        Self::from_state(config, state)
    }

    /// A solver continuing from a saved state.
    pub fn from_state(config: SolverConfig, state: SolverState) -> Result<Self, SolverError> {
        let kernel = Wendland::new(config.h);
        let cells = CellList::new(
            config.domain,
            kernel.support() + 2.0 * CELL_SKIN * config.h,
            CELL_REACH,
            config.periodic_x,
        );
        let g = config.gravity.length();
        let phase_const = config
            .phases
            .iter()
            .map(|p| PhaseConst {
                rho0: p.eos.rho0,
                rho0_g_over_b: p.eos.rho0 * g / p.eos.b,
                inv_gamma: 1.0 / p.eos.gamma,
            })
            .collect();
        let non_newtonian = !matches!(config.viscosity, Viscosity::Artificial { .. })
            && config.phases.iter().any(|p| !p.rheology.is_newtonian());
        let yield_form =
            non_newtonian && config.phases.iter().any(|p| p.rheology.has_yield_stress());
        let n_obj = config
            .bodies
            .iter()
            .map(|b| b.object as usize + 1)
            .chain(state.particles.object.iter().map(|&o| o as usize + 1))
            .max()
            .unwrap_or(0);
        let mut body_of_object = vec![None; n_obj];
        for (b, d) in config.bodies.iter().enumerate() {
            body_of_object[d.object as usize] = Some(b);
        }
        let n_bodies = config.bodies.len();
        let loaded = config_loaded(&config.bodies);
        let mut s = Solver {
            config,
            kernel,
            particles: state.particles,
            cells,
            time: state.time,
            step: state.step,
            dt_next: state.dt_next,
            last_dt: 0.0,
            rates: Vec::new(),
            packed: Packed::default(),
            pos0: Vec::new(),
            vel0: Vec::new(),
            rho0: Vec::new(),
            buf_v: Vec::new(),
            buf_r: Vec::new(),
            phase_const,
            wall_state: Vec::new(),
            wall_tau: Vec::new(),
            concentration: Vec::new(),
            xsph_dv: Vec::new(),
            non_newtonian,
            yield_form,
            bodies: state.bodies,
            bodies0: Vec::new(),
            loads: vec![Load::default(); n_bodies],
            body_of_object,
            loaded,
            timers: StageTimers::default(),
        };
        s.check()?;
        s.rebuild_cells()?;
        Ok(s)
    }

    /// The state to save for an exact restart.
    pub fn state(&self) -> SolverState {
        SolverState {
            time: self.time,
            step: self.step,
            dt_next: self.dt_next,
            particles: self.particles.clone(),
            bodies: self.bodies.clone(),
        }
    }

    /// The state of each rigid body.
    pub fn bodies(&self) -> &[BodyState] {
        &self.bodies
    }

    /// The configuration.
    pub fn config(&self) -> &SolverConfig {
        &self.config
    }
    /// The kernel.
    pub fn kernel(&self) -> &Wendland {
        &self.kernel
    }
    /// The particles, in the current (cell) order.
    pub fn particles(&self) -> &Particles {
        &self.particles
    }
    /// The cell list, valid for the current positions after [`Solver::prepare_output`].
    pub fn cells(&self) -> &CellList {
        &self.cells
    }
    /// Physical time (s).
    pub fn time(&self) -> Real {
        self.time
    }
    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }
    /// The time step of the last step (s).
    pub fn last_dt(&self) -> Real {
        self.last_dt
    }
    /// The time step the next step will use (s).
    pub fn dt_next(&self) -> Real {
        self.dt_next
    }
    /// Time spent per stage so far.
    pub fn timers(&self) -> StageTimers {
        self.timers
    }

    /// Pressure (Pa) of particle `i` from its density.
    pub fn pressure(&self, i: usize) -> Real {
        let p = &self.particles;
        self.config.phases[p.phase[i] as usize]
            .eos
            .pressure(p.rho[i])
    }

    /// Re-sorts the cell list for the current positions so that probes can query it. Sorting is
    /// idempotent, so this does not change the course of the run.
    pub fn prepare_output(&mut self) -> Result<(), SolverError> {
        self.rebuild_cells()
    }

    fn rebuild_cells(&mut self) -> Result<(), SolverError> {
        let t0 = Instant::now();
        let r = self.cells.rebuild(&mut self.particles);
        self.timers.neighbours += t0.elapsed();
        r.map_err(|e| {
            let p = self.particles.pos[e.index];
            if !p.is_finite() {
                SolverError::NotFinite {
                    step: self.step,
                    time: self.time,
                    id: self.particles.id[e.index],
                }
            } else {
                self.left_domain(e.index)
            }
        })
    }

    fn left_domain(&self, i: usize) -> SolverError {
        let d = self.config.domain;
        SolverError::LeftDomain {
            step: self.step,
            time: self.time,
            id: self.particles.id[i],
            x: self.particles.pos[i].x,
            z: self.particles.pos[i].y,
            domain: format!(
                "x {:.3}..{:.3}, z {:.3}..{:.3} m",
                d.min.x, d.max.x, d.min.y, d.max.y
            ),
        }
    }

    /// Lets the fluid settle for `duration` (s) before the run's clock starts: steps as usual
    /// with the fluid's velocities multiplied after each step by exp(-dt / tau), tau =
    /// `duration` / [`SETTLE_TIME_CONSTANTS`], then sets them to zero and the clock back to where
    /// it was. The pressures and positions keep what the settling gave them: a state of rest of
    /// the discrete equations rather than of the continuous ones the case was built from (the
    /// hydrostatic kink at a two-liquid interface, which the kernel smooths over 2h, otherwise
    /// sets the interface moving at the start). Every body is held where it starts (all its
    /// DOFs locked, a prescribed one at its value at the start) for the whole settling, and
    /// starts from there at rest or with its prescribed motion. Returns the number of steps taken
    /// and each body's fluid load averaged over the settling's last quarter
    /// ([`SETTLE_LOAD_WINDOW`]), with the time-step as weight: the load the discrete fluid puts
    /// on the body held still (N/m, and N m/m about its centre of mass). `stop` is asked before
    /// each step: when it says true the settling ends there and `Ok(None)` is returned, the
    /// bodies' degrees of freedom restored but the fluid left as it was (a run stopped by its
    /// user while settling starts again from its case).
    pub fn settle(
        &mut self,
        duration: Real,
        stop: &dyn Fn() -> bool,
    ) -> Result<Option<(u64, Vec<Load>)>, SolverError> {
        let tau = duration / SETTLE_TIME_CONSTANTS;
        let t_start = self.time;
        // Each DOF held at its value at the start: a free or locked one where it is, a
        // prescribed one at its motion's displacement then.
        let held: Vec<[Dof; 3]> = (self.config.bodies.iter_mut())
            .map(|d| {
                let hold = d.dofs.clone().map(|dof| match dof {
                    Dof::Prescribed(m) => {
                        Dof::Prescribed(Motion::Table(vec![(0.0, m.at(t_start).0)]))
                    }
                    _ => Dof::Locked,
                });
                std::mem::replace(&mut d.dofs, hold)
            })
            .collect();
        self.loaded = vec![true; self.bodies.len()];
        let mut sum = vec![Load::default(); self.bodies.len()];
        let mut weight = 0.0;
        let mut n = 0;
        let mut stopped = false;
        let result = loop {
            if self.time - t_start >= duration - 1e-12 {
                break Ok(());
            }
            if stop() {
                stopped = true;
                break Ok(());
            }
            let dt = match self.step() {
                Ok(dt) => dt,
                Err(e) => break Err(e),
            };
            let f = (-dt / tau).exp();
            let nb = self.particles.n_bound;
            self.particles.vel[nb..]
                .par_iter_mut()
                .with_min_len(4096)
                .for_each(|v| *v *= f);
            if self.time - t_start > (1.0 - SETTLE_LOAD_WINDOW) * duration {
                for (s, l) in sum.iter_mut().zip(&self.loads) {
                    s.force += l.force * dt;
                    s.moment += l.moment * dt;
                }
                weight += dt;
            }
            n += 1;
        };
        for (d, dofs) in self.config.bodies.iter_mut().zip(held) {
            d.dofs = dofs;
        }
        self.loaded = config_loaded(&self.config.bodies);
        result?;
        if stopped {
            return Ok(None);
        }
        let nb = self.particles.n_bound;
        self.particles.vel[nb..].fill(Vector::ZERO);
        self.time = t_start;
        // Held, the bodies are where they started; their velocities are those of their DOFs now.
        for (s, d) in self.bodies.iter_mut().zip(&self.config.bodies) {
            *s = d.initial_state();
        }
        self.place_bodies();
        if weight > 0.0 {
            for s in &mut sum {
                s.force /= weight;
                s.moment /= weight;
            }
        }
        Ok(Some((n, sum)))
    }

    /// Sets body `b`'s mass (kg/m) and moment of inertia about its centre of mass (kg m^2/m),
    /// for instance to the mass that [`Solver::settle`]'s vertical load says would float it
    /// where it is. Fails for a body that does not exist or a mass or inertia not finite and
    /// positive.
    pub fn set_body_mass(
        &mut self,
        b: usize,
        mass: Real,
        inertia: Real,
    ) -> Result<(), SolverError> {
        let n = self.config.bodies.len();
        let Some(d) = self.config.bodies.get_mut(b) else {
            return Err(SolverError::BodyMass {
                body: b,
                bodies: n,
                mass,
                inertia,
            });
        };
        if !(mass.is_finite() && mass > 0.0 && inertia.is_finite() && inertia > 0.0) {
            return Err(SolverError::BodyMass {
                body: b,
                bodies: n,
                mass,
                inertia,
            });
        }
        d.mass = mass;
        d.inertia = inertia;
        Ok(())
    }

    /// Advances one Symplectic Position Verlet step; returns the dt used (s).
    pub fn step(&mut self) -> Result<Real, SolverError> {
        let dt = self.dt_next;
        let half = 0.5 * dt;
        let g = self.config.gravity;
        let nb = self.particles.n_bound;

        // Predictor: rates at n.
        self.rebuild_cells()?;
        let lim_p = self.evaluate();
        let t0 = Instant::now();
        {
            let p = &mut self.particles;
            self.pos0.clone_from(&p.pos);
            self.vel0.clone_from(&p.vel);
            self.rho0.clone_from(&p.rho);
            let rates = &self.rates;
            let pc = &self.phase_const;
            let (_, pos_f) = p.pos.split_at_mut(nb);
            let (_, vel_f) = p.vel.split_at_mut(nb);
            let (rho_b, rho_f) = p.rho.split_at_mut(nb);
            if self.config.walls == WallModel::Dbc {
                rho_b.par_iter_mut().enumerate().for_each(|(i, r)| {
                    *r =
                        dbc::clamp_density(*r + half * rates[i].drho, pc[p.phase[i] as usize].rho0);
                });
            }
            (pos_f, vel_f, rho_f)
                .into_par_iter()
                .enumerate()
                .with_min_len(1024)
                .for_each(|(k, (x, v, r))| {
                    let ra = &rates[nb + k];
                    *r += half * ra.drho;
                    *x += *v * half;
                    *v += (ra.acc + g) * half;
                });
        }
        if !self.bodies.is_empty() {
            self.bodies0.clone_from(&self.bodies);
            let t = self.time;
            for (b, def) in self.config.bodies.iter().enumerate() {
                self.bodies[b] = def.predictor(&self.bodies0[b], self.loads[b], g, t, half);
            }
            self.place_bodies();
        }
        self.timers.integrate += t0.elapsed();

        // Corrector: rates at n + 1/2. The cells are h + CELL_SKIN h wide and scanned two deep,
        // so the predictor's sort still finds every pair closer than 2h while no particle has
        // moved more than CELL_SKIN h since; at CFL 0.2 a half step moves a particle at most 0.01 h. Otherwise
        // (a larger CFL, a violent flow) the particles are sorted again.
        let t0 = Instant::now();
        let moved = self
            .particles
            .pos
            .par_iter()
            .zip(self.pos0.par_iter())
            .with_min_len(4096)
            .map(|(a, b)| (*a - *b).length_squared())
            .reduce(|| 0.0, Real::max);
        self.timers.neighbours += t0.elapsed();
        let skin = CELL_SKIN * self.kernel.h;
        if moved.is_nan() || moved > skin * skin {
            self.wrap_periodic();
            self.rebuild_cells()?;
            let t0 = Instant::now();
            let perm = self.cells.perm();
            permute_vec(&mut self.pos0, perm, &mut self.buf_v);
            permute_vec(&mut self.vel0, perm, &mut self.buf_v);
            permute_vec(&mut self.rho0, perm, &mut self.buf_r);
            self.timers.neighbours += t0.elapsed();
        }
        let lim_c = self.evaluate();
        self.concentration_sums();
        self.xsph_sums();
        let t0 = Instant::now();
        {
            let p = &mut self.particles;
            let rates = &self.rates;
            let pc = &self.phase_const;
            let (pos0, vel0, rho0) = (&self.pos0, &self.vel0, &self.rho0);
            let (_, pos_f) = p.pos.split_at_mut(nb);
            let (_, vel_f) = p.vel.split_at_mut(nb);
            let (rho_b, rho_f) = p.rho.split_at_mut(nb);
            let phase = &p.phase;
            if self.config.walls == WallModel::Dbc {
                rho_b.par_iter_mut().enumerate().for_each(|(i, r)| {
                    let rn = corrector_density(rho0[i], *r, rates[i].drho, dt);
                    *r = dbc::clamp_density(rn, pc[phase[i] as usize].rho0);
                });
            }
            (pos_f, vel_f, rho_f)
                .into_par_iter()
                .enumerate()
                .with_min_len(1024)
                .for_each(|(k, (x, v, r))| {
                    let i = nb + k;
                    let ra = &rates[i];
                    let v_new = vel0[i] + (ra.acc + g) * dt;
                    *x = pos0[i] + (vel0[i] + v_new) * half;
                    *v = v_new;
                    *r = corrector_density(rho0[i], *r, ra.drho, dt);
                });
        }
        if !self.bodies.is_empty() {
            let t = self.time;
            for (b, def) in self.config.bodies.iter().enumerate() {
                self.bodies[b] = def.corrector(&self.bodies0[b], self.loads[b], g, t, dt);
            }
            self.contact();
            self.place_bodies();
        }
        self.shift_particles(dt);
        self.xsph_move(dt);
        self.damp(dt);
        self.wrap_periodic();
        self.time += dt;
        self.step += 1;
        self.last_dt = dt;
        let ts = self.config.time_step;
        let (h, c0) = (self.kernel.h, self.config.c0);
        self.dt_next = ts.dt(lim_p, h, c0).min(ts.dt(lim_c, h, c0));
        let dt_flow = ts.dt_flow(lim_p, h, c0).min(ts.dt_flow(lim_c, h, c0));
        self.timers.integrate += t0.elapsed();

        let t0 = Instant::now();
        let r = self.check();
        self.timers.checks += t0.elapsed();
        r?;
        if dt_flow < ts.dt_min {
            return Err(SolverError::TimeStepTooSmall {
                step: self.step,
                time: self.time,
                dt: dt_flow,
                dt_min: ts.dt_min,
            });
        }
        Ok(dt)
    }

    /// Places every body particle rigidly from its body's current state: position, velocity and
    /// ghost offset.
    fn place_bodies(&mut self) {
        let nb = self.particles.n_bound;
        let defs = &self.config.bodies;
        let states = &self.bodies;
        let map = &self.body_of_object;
        let p = &mut self.particles;
        let (ids, objects) = (&p.id, &p.object);
        p.pos[..nb]
            .par_iter_mut()
            .zip(p.vel[..nb].par_iter_mut())
            .zip(p.ghost.par_iter_mut())
            .enumerate()
            .with_min_len(1024)
            .for_each(|(i, ((x, v), gh))| {
                if let Some(b) = map[objects[i] as usize] {
                    let def = &defs[b];
                    let k = def
                        .local_index(ids[i])
                        .expect("body particle ids are the body's");
                    (*x, *v, *gh) = def.place(&states[b], k);
                }
            });
    }

    /// Keeps bodies off the fixed walls: a body particle closer than [`CONTACT_CLEARANCE`] dp to
    /// a wall face pushes the body back along the face normal by the deepest such penetration,
    /// over its free translations, and its velocity into the wall is removed (a perfectly
    /// inelastic contact; no friction).
    fn contact(&mut self) {
        if self.config.contact_faces.is_empty() {
            return;
        }
        let clear = CONTACT_CLEARANCE * self.config.dp;
        let faces = &self.config.contact_faces;
        for (b, def) in self.config.bodies.iter().enumerate() {
            if !def.has_free_dof() {
                continue;
            }
            let s = self.bodies[b];
            // Deepest penetration (m) and its direction, out of the wall.
            let deepest = def
                .local
                .par_iter()
                .enumerate()
                .map(|(k, _)| {
                    let (x, _, _) = def.place(&s, k);
                    faces
                        .iter()
                        .filter_map(|f| f.nearest(x))
                        .filter(|(_, d)| *d < clear && *d > 0.0)
                        .map(|(q, d)| (clear - d, (x - q) / d))
                        .fold((0.0, Vector::ZERO), |a, c| if c.0 > a.0 { c } else { a })
                })
                .reduce(|| (0.0, Vector::ZERO), |a, c| if c.0 > a.0 { c } else { a });
            let (pen, n) = deepest;
            if pen <= 0.0 {
                continue;
            }
            let st = &mut self.bodies[b];
            let free = |k: usize| def.dofs[k] == crate::bodies::Dof::Free;
            let push = n * pen;
            let into = st.vel.dot(n).min(0.0);
            if free(0) {
                st.center.x += push.x;
                st.vel.x -= into * n.x;
            }
            if free(1) {
                st.center.y += push.y;
                st.vel.y -= into * n.y;
            }
        }
    }

    /// Applies the damping zones to the fluid's velocities after a step of `dt` (s).
    fn damp(&mut self, dt: Real) {
        if self.config.damping.is_empty() {
            return;
        }
        let nb = self.particles.n_bound;
        let zones = &self.config.damping;
        let p = &mut self.particles;
        let pos = &p.pos;
        p.vel[nb..]
            .par_iter_mut()
            .enumerate()
            .with_min_len(4096)
            .for_each(|(k, v)| {
                let x = pos[nb + k].x;
                for z in zones {
                    *v *= z.factor(x, dt);
                }
            });
    }

    /// With shifting on, each fluid particle's concentration gradient and position divergence
    /// at the corrector's half-step state (packed, and still in `particles.pos`), into
    /// `concentration`, for [`Self::shift_particles`].
    fn concentration_sums(&mut self) {
        if self.config.shifting == Shifting::None {
            return;
        }
        let t0 = Instant::now();
        let nb = self.particles.n_bound;
        let ctx = solver_context!(self);
        let pos = &self.particles.pos;
        per_fluid(nb, pos.len(), &mut self.concentration, |i| {
            ctx.concentration(pos[i])
        });
        self.timers.forces += t0.elapsed();
    }

    /// Particle shifting (`shifting.rs`) at the end of a step of `dt` (s): each fluid particle
    /// moves by its shift, from [`Self::concentration_sums`] and its new speed. Nothing without
    /// shifting.
    fn shift_particles(&mut self, dt: Real) {
        let s = self.config.shifting;
        if s == Shifting::None {
            return;
        }
        let nb = self.particles.n_bound;
        let (h, dp) = (self.kernel.h, self.config.dp);
        let p = &mut self.particles;
        p.pos[nb..]
            .par_iter_mut()
            .zip(p.vel[nb..].par_iter())
            .zip(self.concentration.par_iter())
            .with_min_len(4096)
            .for_each(|((x, v), (grad_c, div_r))| {
                *x += shifting::shift(s, *grad_c, *div_r, v.length(), h, dp, dt);
            });
    }

    /// With XSPH on, each fluid particle's sum_b m_b / rho_ab (v_b - v_a) W_ab over its fluid
    /// neighbours at the corrector's half-step state (packed), into `xsph_dv`.
    fn xsph_sums(&mut self) {
        if self.config.xsph == 0.0 {
            return;
        }
        let t0 = Instant::now();
        let nb = self.particles.n_bound;
        let ctx = solver_context!(self);
        let pos = &self.particles.pos;
        per_fluid(nb, pos.len(), &mut self.xsph_dv, |i| ctx.xsph(pos[i], i));
        self.timers.forces += t0.elapsed();
    }

    /// XSPH at the end of a step of `dt` (s): each fluid particle moves by dt epsilon times its
    /// sum from [`Self::xsph_sums`], toward its neighbours' mean velocity. Its velocity (the
    /// momentum) is kept. Nothing with epsilon 0.
    fn xsph_move(&mut self, dt: Real) {
        let eps = self.config.xsph;
        if eps == 0.0 {
            return;
        }
        let nb = self.particles.n_bound;
        self.particles.pos[nb..]
            .par_iter_mut()
            .zip(self.xsph_dv.par_iter())
            .with_min_len(4096)
            .for_each(|(x, dv)| *x += *dv * (eps * dt));
    }

    /// Moves fluid particles that crossed a periodic side back into the domain.
    fn wrap_periodic(&mut self) {
        if !self.config.periodic_x {
            return;
        }
        let nb = self.particles.n_bound;
        let cells = &self.cells;
        self.particles.pos[nb..]
            .par_iter_mut()
            .with_min_len(4096)
            .for_each(|x| x.x = cells.wrap_x(x.x));
    }

    /// The force (N/m) and moment about the origin (N m/m, counter-clockwise positive) that the
    /// fluid exerts on each of `n_objects` walls or bodies at the current state, summed over their
    /// particles: m_b times the acceleration the fluid's pressure and viscous terms give them,
    /// the exact reaction of what the fluid feels. The moment about another point P is
    /// M - (P_x F_z - P_z F_x). It re-sorts the particles (idempotent, as
    /// [`Solver::prepare_output`]) and sets mDBC's boundary densities for the current state, which
    /// the next step recomputes anyway, so calling it does not change the course of the run.
    pub fn object_forces(&mut self, n_objects: usize) -> Result<Vec<(Vector, Real)>, SolverError> {
        self.rebuild_cells()?;
        let t0 = Instant::now();
        self.pack();
        let visc = self.loop_visc_code();
        let ctx = solver_context!(self);
        let p = &self.particles;
        let all: Vec<usize> = (0..p.n_bound).collect();
        let acc = interaction::boundary_accelerations(&ctx, &all, visc);
        let mut out = vec![(Vector::ZERO, 0.0); n_objects];
        for (i, a) in acc.iter().enumerate() {
            let o = p.object[i] as usize;
            if o < n_objects {
                let f = *a * p.mass[i];
                out[o].0 += f;
                out[o].1 += p.pos[i].perp_dot(f);
            }
        }
        self.timers.forces += t0.elapsed();
        Ok(out)
    }

    /// Checks every particle: finite, inside the domain, density within limits.
    fn check(&self) -> Result<(), SolverError> {
        let p = &self.particles;
        let dom = self.config.domain;
        let (lo, hi) = self.config.density_ratio_limits;
        let pc = &self.phase_const;
        // Under mDBC a boundary particle's density is not a state but an extrapolation from its
        // ghost node, remade every evaluation: only its finiteness is checked.
        let derived = match self.config.walls {
            WallModel::Mdbc(_) => p.n_bound,
            WallModel::Dbc => 0,
        };
        let bad = |i: usize| -> bool {
            let r0 = pc[p.phase[i] as usize].rho0;
            let rho = p.rho[i];
            !(p.pos[i].is_finite()
                && p.vel[i].is_finite()
                && rho.is_finite()
                && dom.contains(p.pos[i])
                && (i < derived || (rho >= lo * r0 && rho <= hi * r0)))
        };
        if let Some(i) = (0..p.len())
            .into_par_iter()
            .with_min_len(4096)
            .position_first(bad)
        {
            let rho = p.rho[i];
            let (step, time, id) = (self.step, self.time, p.id[i]);
            if !(p.pos[i].is_finite() && p.vel[i].is_finite() && rho.is_finite()) {
                return Err(SolverError::NotFinite { step, time, id });
            }
            if !dom.contains(p.pos[i]) {
                return Err(self.left_domain(i));
            }
            let r0 = pc[p.phase[i] as usize].rho0;
            return Err(SolverError::DensityOutOfRange {
                step,
                time,
                id,
                x: p.pos[i].x,
                z: p.pos[i].y,
                rho,
                min: lo * r0,
                max: hi * r0,
            });
        }
        Ok(())
    }

    /// Packs the current state for the neighbour loop, with mDBC's boundary values when the
    /// walls are mDBC.
    fn pack(&mut self) {
        let sps_on =
            matches!(self.config.viscosity, Viscosity::LaminarSps { .. }) || self.yield_form;
        let dry_rule = self.config.dry_wall_rule && matches!(self.config.walls, WallModel::Mdbc(_));
        self.packed.update(
            &self.particles,
            &self.config.phases,
            &self.cells,
            sps_on,
            dry_rule,
        );
        if let WallModel::Mdbc(slip) = self.config.walls {
            self.apply_mdbc(slip);
        }
        if self.yield_form {
            self.extrapolate_wall_stress();
        }
    }

    /// mDBC: every boundary particle's density and the velocity the fluid sees at it, from its
    /// ghost node, written to the particle (density) and the packed arrays (both).
    fn apply_mdbc(&mut self, slip: Slip) {
        let nb = self.particles.n_bound;
        let ctx = solver_context!(self);
        let p = &self.particles;
        let pc = &self.phase_const;
        let deadband = mdbc::APPROACH_DEADBAND * self.config.c0;
        let rule = self.config.dry_wall_rule;
        (0..nb)
            .into_par_iter()
            .with_min_len(64)
            .map(|i| {
                let g = p.pos[i] + p.ghost[i];
                let sums = ctx.ghost_sums(g);
                // The solid fraction only matters where the node sees some fluid (the walls'
                // buried rows see none and skip the sum).
                let solid = rule.then(|| {
                    if sums.shepard() >= mdbc::MIN_SHEPARD_VELOCITY {
                        ctx.solid_shepard(g)
                    } else {
                        0.0
                    }
                });
                let rho0 = pc[p.phase[i] as usize].rho0;
                mdbc::boundary_state(&sums, p.ghost[i], solid, rho0, p.vel[i], slip, deadband)
            })
            .collect_into_vec(&mut self.wall_state);
        let phases = &self.config.phases;
        for (i, b) in self.wall_state.iter().enumerate() {
            let eos = &phases[self.particles.phase[i] as usize].eos;
            self.packed
                .set_boundary(i, b, eos.rho0, eos.pressure(b.rho));
            self.particles.rho[i] = b.rho;
        }
    }

    /// The neighbour loop's viscous variant: the configured one, or the one with the stress term
    /// when a phase has a yield stress (that term carries the yield part, with or without SPS).
    fn loop_visc_code(&self) -> u8 {
        if self.yield_form {
            interaction::VISC_LAMINAR_SPS
        } else {
            visc_code(&self.config.viscosity)
        }
    }

    /// Gives every boundary particle the Shepard average of the fluid's stress (the packed
    /// tau/rho^2, SPS and yield parts) at its ghost node (under DBC at the particle itself), in
    /// the packed arrays only: the stress term then sees the stress continued into the wall
    /// instead of a jump to zero.
    fn extrapolate_wall_stress(&mut self) {
        let nb = self.particles.n_bound;
        let ctx = solver_context!(self);
        let p = &self.particles;
        let mdbc = matches!(self.config.walls, WallModel::Mdbc(_));
        (0..nb)
            .into_par_iter()
            .with_min_len(64)
            .map(|i| {
                let g = if mdbc {
                    p.pos[i] + p.ghost[i]
                } else {
                    p.pos[i]
                };
                ctx.shepard_stress(g)
            })
            .collect_into_vec(&mut self.wall_tau);
        self.packed.set_boundary_stress(&self.wall_tau);
    }

    /// One force evaluation at the current state: fills `rates`, updates the SPS stresses and the
    /// apparent viscosities, and returns the time-step limits.
    fn evaluate(&mut self) -> StepLimits {
        let t0 = Instant::now();
        self.pack();
        let p = &self.particles;
        let visc = self.loop_visc_code();
        let diff = match self.config.diffusion {
            DensityDiffusion::None => interaction::DIFF_NONE,
            DensityDiffusion::Molteni { .. } => interaction::DIFF_MOLTENI,
            DensityDiffusion::Fourtakas { .. } => interaction::DIFF_FOURTAKAS,
        };
        let ctx = solver_context!(self);
        let nb = p.n_bound;
        interaction::compute_rates(&ctx, nb, p.len(), visc, diff, &mut self.rates);
        if self.loaded.contains(&true) {
            body_loads(
                &ctx,
                visc,
                p,
                &self.body_of_object,
                &self.loaded,
                &self.bodies,
                &mut self.loads,
            );
        }
        // One pass over the fluid: the SPS stresses and the apparent viscosities for the next
        // evaluation, and the time-step limits (the new viscosities are the ones the next step
        // integrates with).
        let sps = match self.config.viscosity {
            Viscosity::LaminarSps { cs, ci } => Some((cs, ci)),
            _ => None,
        };
        let non_newtonian = self.non_newtonian;
        let dp = self.config.dp;
        let rates = &self.rates;
        let phases = &self.config.phases;
        let yield_form = self.yield_form;
        let p = &mut self.particles;
        let (rho, vel, phase) = (&p.rho, &p.vel, &p.phase);
        let lim = p.sps_tau[nb..]
            .par_iter_mut()
            .zip(p.nu[nb..].par_iter_mut())
            .enumerate()
            .with_min_len(1024)
            .map(|(k, (tau, nu))| {
                let i = nb + k;
                let r = &rates[i];
                // The yield part of an HBP phase's viscosity, which enters through the stress
                // tensor (with the SPS stress) instead of the pair viscosity.
                let mut nu_yield = 0.0;
                if let Some((cs, ci)) = sps {
                    *tau = sps::sps_tau(r.grad_v, rho[i], dp, cs, ci);
                } else if yield_form {
                    *tau = SymTensor::ZERO;
                }
                if non_newtonian {
                    let ph = &phases[phase[i] as usize];
                    if !ph.rheology.is_newtonian() {
                        let gd = rheology::shear_rate(r.grad_v);
                        let (nu_pair, nu_y) = ph.rheology.nu_split(gd, ph.eos.rho0);
                        *nu = nu_pair;
                        nu_yield = nu_y;
                        if nu_y > 0.0 {
                            let t = rheology::deviatoric_stress(r.grad_v, nu_y * ph.eos.rho0);
                            let inv_rho2 = 1.0 / (rho[i] * rho[i]);
                            tau.xx += t.xx * inv_rho2;
                            tau.xz += t.xz * inv_rho2;
                            tau.zz += t.zz * inv_rho2;
                        }
                    }
                }
                StepLimits {
                    acc_max: r.acc.length_squared(),
                    vel_max: vel[i].length_squared(),
                    visc_max: r.visc,
                    nu_max: *nu + nu_yield,
                }
            })
            .reduce(StepLimits::default, StepLimits::max);
        self.timers.forces += t0.elapsed();
        StepLimits {
            acc_max: lim.acc_max.sqrt(),
            vel_max: lim.vel_max.sqrt(),
            ..lim
        }
    }
}

/// The monomorphised loop's code for a viscous model.
fn visc_code(v: &Viscosity) -> u8 {
    match v {
        Viscosity::Artificial { .. } => interaction::VISC_ARTIFICIAL,
        Viscosity::Laminar => interaction::VISC_LAMINAR,
        Viscosity::LaminarSps { .. } => interaction::VISC_LAMINAR_SPS,
    }
}

/// The neighbour loop's context for the current packed state.
fn context<'a>(
    config: &'a SolverConfig,
    packed: &'a Packed,
    cells: &'a CellList,
    h: Real,
    pc: &'a [PhaseConst],
    grad: bool,
) -> Context<'a> {
    Context {
        packed,
        cells,
        h,
        c0: config.c0,
        alpha: match config.viscosity {
            Viscosity::Artificial { alpha } => alpha,
            _ => 0.0,
        },
        delta: config.diffusion.delta(),
        gravity_dir: config.gravity.normalize_or_zero(),
        walls: config.walls,
        pc,
        grad,
        dry_reach2: {
            let (a, b) = mdbc::DRY_REACH;
            let d2 = config.dp * config.dp;
            (a * a * d2, 1.0 / (b * b * d2 - a * a * d2))
        },
        inv_dry_reach_speed: 1.0 / (mdbc::DRY_REACH_SPEED * config.c0),
    }
}

/// For each body, whether the fluid's load on it moves it (some DOF is free).
fn config_loaded(bodies: &[BodyDef]) -> Vec<bool> {
    bodies.iter().map(BodyDef::has_free_dof).collect()
}

/// The fluid's load on each body `counted` (those with a free DOF, or all while settling), from
/// the packed state: the force summed over its particles and the moment about its current
/// centre of mass, into `loads` (zero for the others).
fn body_loads(
    ctx: &Context,
    visc: u8,
    p: &Particles,
    map: &[Option<usize>],
    counted: &[bool],
    states: &[BodyState],
    loads: &mut [Load],
) {
    let idx: Vec<usize> = (0..p.n_bound)
        .filter(|&i| map[p.object[i] as usize].is_some_and(|b| counted[b]))
        .collect();
    let acc = interaction::boundary_accelerations(ctx, &idx, visc);
    for l in loads.iter_mut() {
        *l = Load::default();
    }
    for (&i, a) in idx.iter().zip(&acc) {
        let b = map[p.object[i] as usize].expect("a body particle");
        let f = *a * p.mass[i];
        let l = &mut loads[b];
        l.force += f;
        l.moment += (p.pos[i] - states[b].center).perp_dot(f);
    }
}
