//! The neighbour loop: every term of the momentum and continuity equations for one particle,
//! summed over its neighbours, eight candidate neighbours at a time (`wide::f32x8`).
//!
//! The cell list stores the candidates of each 3-cell row as one contiguous index range, so eight
//! consecutive candidates load straight from the packed arrays. Lanes past the range end are
//! masked; candidates outside the kernel support get F = 0, so every term (each proportional to
//! grad W) vanishes for them exactly, and so does the self-pair (r_ab = 0). Sums run in a fixed
//! order (lane by lane, then across lanes), whatever the thread count.
//!
//! Precision: the state (positions, velocities, densities) is f64; the pair terms are evaluated in
//! f32, as DualSPHysics does. Positions enter as offsets from each particle's cell corner plus
//! whole cells, so r_ab keeps a relative precision of 1e-7 of the cell size however large the
//! domain; densities enter the diffusion term as deviations from rho0, so density differences keep
//! 1e-6 kg/m3. Each rate is summed over about 30 neighbours in f32 and stored in f64.

use crate::boundary::mdbc::{BoundaryState, GhostSums};
use crate::boundary::WallModel;
use crate::eos::Phase;
use crate::forces::{continuity, diffusion, pressure, sps, viscosity};
use crate::math::{Real, SymTensor, Tensor, Vector};
use crate::neighbors::CellList;
use crate::particles::Particles;
use rayon::prelude::*;
use wide::f32x8;

/// Rates of change of one particle from one force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rates {
    /// Acceleration without gravity (m/s^2).
    pub acc: Vector,
    /// Density rate d rho/dt (kg/m^3/s).
    pub drho: Real,
    /// Velocity gradient (1/s), for the SPS stress and the shear rate of non-Newtonian phases.
    pub grad_v: Tensor,
    /// Largest v_ab . r_ab / (r_ab^2 + eta^2) over this particle's neighbours (1/s).
    pub visc: Real,
}

/// Per-particle values the loop reads for neighbours, one f32 array each (structure of arrays),
/// with `PAD` finite entries past the end so that an eight-lane load never leaves the arrays.
#[derive(Default, Debug, Clone)]
pub struct Packed {
    xl: Vec<f32>,
    zl: Vec<f32>,
    cx: Vec<f32>,
    vx: Vec<f32>,
    vz: Vec<f32>,
    /// Velocity the viscous terms see at a boundary particle (the boundary block only, plus
    /// `PAD`): its own under DBC, the mDBC no-slip or free-slip velocity.
    wvx: Vec<f32>,
    wvz: Vec<f32>,
    rho: Vec<f32>,
    drho0: Vec<f32>,
    vol: Vec<f32>,
    mass: Vec<f32>,
    press: Vec<f32>,
    txx: Vec<f32>,
    txz: Vec<f32>,
    tzz: Vec<f32>,
    phase: Vec<f32>,
    nu: Vec<f32>,
    /// How wet each boundary particle's ghost node is (the boundary block only, plus `PAD`): 1
    /// under DBC and under mDBC without the dry-wall rule, else [`BoundaryState::wet`].
    wet: Vec<f32>,
    /// Each particle's compression term of the dry-wall share (0 to 1; 0 for boundary
    /// particles, and for all without the rule): mdbc::compression_share.
    comp: Vec<f32>,
}

const PAD: usize = 8;

fn fill<F: Fn(usize) -> f32 + Sync + Send>(v: &mut Vec<f32>, n: usize, pad: f32, f: F) {
    (0..n)
        .into_par_iter()
        .with_min_len(4096)
        .map(f)
        .collect_into_vec(v);
    v.extend(std::iter::repeat_n(pad, PAD));
}

impl Packed {
    /// Packs the particles' current values, with each particle's pressure from its phase's
    /// equation of state; `cells` must match the particles' order. `dry_rule`: mDBC's dry-wall
    /// rule is on (without it the compression terms are left at 0, unused).
    pub fn update(
        &mut self,
        p: &Particles,
        phases: &[Phase],
        cells: &CellList,
        sps: bool,
        dry_rule: bool,
    ) {
        let eos = |i: usize| &phases[p.phase[i] as usize].eos;
        let n = p.len();
        let (ox, oz, c) = (cells.origin.x, cells.origin.y, cells.cell);
        fill(&mut self.xl, n, 0.0, |i| {
            let (ix, _) = cells.coords_of(i);
            (p.pos[i].x - (ox + ix as Real * c)) as f32
        });
        fill(&mut self.zl, n, 0.0, |i| {
            let (_, iz) = cells.coords_of(i);
            (p.pos[i].y - (oz + iz as Real * c)) as f32
        });
        fill(&mut self.cx, n, 0.0, |i| cells.coords_of(i).0 as f32);
        fill(&mut self.vx, n, 0.0, |i| p.vel[i].x as f32);
        fill(&mut self.vz, n, 0.0, |i| p.vel[i].y as f32);
        let nbp = p.n_bound + PAD;
        self.wvx.clear();
        self.wvx.extend_from_slice(&self.vx[..nbp]);
        self.wvz.clear();
        self.wvz.extend_from_slice(&self.vz[..nbp]);
        fill(&mut self.rho, n, 1.0, |i| p.rho[i] as f32);
        fill(&mut self.drho0, n, 0.0, |i| (p.rho[i] - eos(i).rho0) as f32);
        fill(&mut self.vol, n, 0.0, |i| (p.mass[i] / p.rho[i]) as f32);
        fill(&mut self.mass, n, 0.0, |i| p.mass[i] as f32);
        fill(&mut self.press, n, 0.0, |i| {
            eos(i).pressure(p.rho[i]) as f32
        });
        fill(&mut self.phase, n, -1.0, |i| p.phase[i] as f32);
        fill(&mut self.nu, n, 0.0, |i| p.nu[i] as f32);
        self.wet.clear();
        self.wet.resize(p.n_bound + PAD, 1.0);
        if dry_rule {
            let nb = p.n_bound;
            fill(&mut self.comp, n, 0.0, |i| {
                if i < nb {
                    0.0
                } else {
                    crate::boundary::mdbc::compression_share(p.rho[i], eos(i).rho0) as f32
                }
            });
        } else if self.comp.len() != n + PAD {
            // All zeros, set once (the rule does not change during a run).
            self.comp.clear();
            self.comp.resize(n + PAD, 0.0);
        }
        if sps {
            fill(&mut self.txx, n, 0.0, |i| p.sps_tau[i].xx as f32);
            fill(&mut self.txz, n, 0.0, |i| p.sps_tau[i].xz as f32);
            fill(&mut self.tzz, n, 0.0, |i| p.sps_tau[i].zz as f32);
        } else {
            for t in [&mut self.txx, &mut self.txz, &mut self.tzz] {
                t.clear();
                t.resize(n + PAD, 0.0);
            }
        }
    }
}

impl Packed {
    /// Overwrites boundary particle `i`'s packed values with those the wall model gave it:
    /// density, pressure, and the velocities the continuity and viscous terms use; `rho0` is its
    /// phase's reference density (kg/m^3).
    pub fn set_boundary(&mut self, i: usize, b: &BoundaryState, rho0: Real, press: Real) {
        self.rho[i] = b.rho as f32;
        self.drho0[i] = (b.rho - rho0) as f32;
        self.vol[i] = self.mass[i] / b.rho as f32;
        self.press[i] = press as f32;
        self.vx[i] = b.v_continuity.x as f32;
        self.vz[i] = b.v_continuity.y as f32;
        self.wvx[i] = b.v_viscous.x as f32;
        self.wvz[i] = b.v_viscous.y as f32;
        self.wet[i] = b.wet as f32;
    }

    /// Overwrites the boundary particles' packed stresses with `taus`, one per boundary particle,
    /// given as tau/rho^2 (m^5 kg^-1 s^-2), the form the SPS term stores.
    pub fn set_boundary_stress(&mut self, taus: &[SymTensor]) {
        for (i, t) in taus.iter().enumerate() {
            self.txx[i] = t.xx as f32;
            self.txz[i] = t.xz as f32;
            self.tzz[i] = t.zz as f32;
        }
    }

    /// r_a - r_b for the eight candidates from `j`: the offsets within the cells plus the whole
    /// cells between them. `xa`, `cxa` are a's offset and cell column; `row_dz` is a's z offset
    /// plus the rows between a's cell and the candidates' row, times `cell` (m).
    #[inline(always)]
    fn r_ab(&self, xa: f32x8, cxa: f32x8, row_dz: f32x8, cell: f32x8, j: usize) -> (f32x8, f32x8) {
        let dx = (xa - load(&self.xl, j)) + (cxa - load(&self.cx, j)) * cell;
        (dx, row_dz - load(&self.zl, j))
    }
}

/// Constants of one phase used in the loop.
#[derive(Clone, Copy, Debug)]
pub struct PhaseConst {
    /// Reference density (kg/m^3).
    pub rho0: Real,
    /// rho0 g / B (1/m).
    pub rho0_g_over_b: Real,
    /// 1/gamma.
    pub inv_gamma: Real,
}

/// Viscous model codes for the monomorphised loop.
pub const VISC_ARTIFICIAL: u8 = 0;
/// Laminar only.
pub const VISC_LAMINAR: u8 = 1;
/// Laminar plus SPS.
pub const VISC_LAMINAR_SPS: u8 = 2;
/// No density diffusion.
pub const DIFF_NONE: u8 = 0;
/// Molteni-Colagrossi.
pub const DIFF_MOLTENI: u8 = 1;
/// Fourtakas.
pub const DIFF_FOURTAKAS: u8 = 2;

/// Everything the loop needs besides the particle arrays.
pub struct Context<'a> {
    /// Packed neighbour values.
    pub packed: &'a Packed,
    /// Cell list matching the current order.
    pub cells: &'a CellList,
    /// Smoothing length h (m).
    pub h: Real,
    /// Speed of sound (m/s).
    pub c0: Real,
    /// Artificial viscosity alpha.
    pub alpha: Real,
    /// delta of the density diffusion.
    pub delta: Real,
    /// Unit vector along gravity.
    pub gravity_dir: Vector,
    /// Wall model.
    pub walls: WallModel,
    /// Per-phase constants.
    pub pc: &'a [PhaseConst],
    /// Sum the velocity gradient (`Rates::grad_v`) even without SPS: a non-Newtonian phase
    /// needs its shear rate.
    pub grad: bool,
    /// The squared distance (m^2) within which a dry boundary particle takes its full share in
    /// a fluid neighbour's P_a pressure term, and 1 / the width (m^-2) of the squared distances
    /// over which that share falls to none (mdbc::DRY_REACH times dp).
    pub dry_reach2: (Real, Real),
    /// 1 / the relative speed (s/m) at which a dry boundary particle takes its full share in a
    /// fluid neighbour's P_a term whatever the distance (mdbc::DRY_REACH_SPEED times c0).
    pub inv_dry_reach_speed: Real,
}

/// Eight consecutive values starting at `j`.
///
/// Every array is padded with `PAD` entries, and `j` is always below the particle count (it is an
/// index from the cell list), so `j + 8 <= len` holds; the debug build checks it.
#[inline(always)]
fn load(s: &[f32], j: usize) -> f32x8 {
    debug_assert!(j + 8 <= s.len());
    // SAFETY: j + 8 <= s.len() as argued above; the read is unaligned-safe.
    let a: [f32; 8] = unsafe { std::ptr::read_unaligned(s.as_ptr().add(j) as *const [f32; 8]) };
    f32x8::new(a)
}

/// Kernel constants in f32 lanes.
struct KernelLanes {
    alpha_d: f32,
    gfac: f32x8,
    support2: f32x8,
    half_inv_h: f32x8,
    cell: f32x8,
}

impl KernelLanes {
    #[inline(always)]
    fn new(h: Real, cell: Real) -> Self {
        // Wendland C2: F(r) = -(5 aD / h^2)(1 - q/2)^3, aD = 7 / (4 pi h^2).
        let alpha_d = 7.0 / (4.0 * std::f64::consts::PI * h * h);
        KernelLanes {
            alpha_d: alpha_d as f32,
            gfac: f32x8::splat((-5.0 * alpha_d / (h * h)) as f32),
            support2: f32x8::splat((4.0 * h * h) as f32),
            half_inv_h: f32x8::splat((0.5 / h) as f32),
            cell: f32x8::splat(cell as f32),
        }
    }

    /// F(r) in the lanes inside the support and among the `rem` lanes left in the range, else 0.
    #[inline(always)]
    fn f(&self, r2: f32x8, rem: usize) -> (f32x8, f32x8) {
        let mut inside = r2.simd_lt(self.support2);
        if rem < 8 {
            let lanes = f32x8::new([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
            inside &= lanes.simd_lt(f32x8::splat(rem as f32));
        }
        let t = (f32x8::ONE - r2.sqrt() * self.half_inv_h).fast_max(f32x8::ZERO);
        (inside.select(self.gfac * t * t * t, f32x8::ZERO), inside)
    }
}

/// Largest lane.
#[inline(always)]
fn reduce_max(v: f32x8) -> f32 {
    v.to_array().into_iter().fold(f32::NEG_INFINITY, f32::max)
}

impl Context<'_> {
    /// Rates of particle `a` with viscous model `VISC` and diffusion `DIFF`. For a fluid
    /// particle (`WALL` false) every term over fluid and boundary neighbours. For a boundary
    /// particle (`WALL` true) the sums over its fluid neighbours only: the continuity rate
    /// (which DBC integrates) and the acceleration the fluid's pressure and viscous forces give it
    /// (m_a times that is the force on the wall, the exact reaction of what the fluid feels).
    #[inline(always)]
    pub fn particle<const VISC: u8, const DIFF: u8, const WALL: bool>(&self, a: usize) -> Rates {
        let pk = self.packed;
        let h = self.h;
        let kl = KernelLanes::new(h, self.cells.cell);
        let eta2 = f32x8::splat((0.01 * h * h) as f32);
        let one = f32x8::ONE;
        let zero = f32x8::ZERO;

        let xa = f32x8::splat(pk.xl[a]);
        let za = f32x8::splat(pk.zl[a]);
        let cxa = f32x8::splat(pk.cx[a]);
        let vxa = f32x8::splat(pk.vx[a]);
        let vza = f32x8::splat(pk.vz[a]);
        // A boundary particle's viscous velocity (only boundary particles have one).
        let (wvxa, wvza) = if WALL {
            (f32x8::splat(pk.wvx[a]), f32x8::splat(pk.wvz[a]))
        } else {
            (vxa, vza)
        };
        let rho_a_s = pk.rho[a];
        let rho_a = f32x8::splat(rho_a_s);
        let drho0_a = f32x8::splat(pk.drho0[a]);
        let inv_rho_a = f32x8::splat(1.0 / rho_a_s);
        let p_a = f32x8::splat(pk.press[a]);
        let phase_a_s = pk.phase[a];
        let phase_a = f32x8::splat(phase_a_s);
        let pca = self.pc[phase_a_s as usize];
        let nu_a = f32x8::splat(pk.nu[a]);
        let tiny = f32x8::splat(1e-30);
        let grad = VISC == VISC_LAMINAR_SPS || (VISC == VISC_LAMINAR && self.grad);
        let avisc = f32x8::splat((2.0 * self.alpha * self.c0 * h) as f32);
        let (txx_a, txz_a, tzz_a) = (
            f32x8::splat(pk.txx[a]),
            f32x8::splat(pk.txz[a]),
            f32x8::splat(pk.tzz[a]),
        );
        let rho0 = f32x8::splat(pca.rho0 as f32);
        let k_h = f32x8::splat(pca.rho0_g_over_b as f32);
        let (gdx, gdz) = (
            f32x8::splat(self.gravity_dir.x as f32),
            f32x8::splat(self.gravity_dir.y as f32),
        );
        // The dry-wall reach: r^2 where the share starts to fall, and 1 / the ramp's width.
        let reach_in = f32x8::splat(self.dry_reach2.0 as f32);
        let reach_span = f32x8::splat(self.dry_reach2.1 as f32);
        let inv_reach_speed = f32x8::splat(self.inv_dry_reach_speed as f32);
        let wet_a = if WALL { f32x8::splat(pk.wet[a]) } else { one };
        // How compressed the fluid particle is, the dry-wall share's third term (0 to 1).
        let compressed_a = if WALL { zero } else { f32x8::splat(pk.comp[a]) };

        let (mut ax, mut az) = (zero, zero);
        let mut div = zero;
        let mut diff = zero;
        let (mut gxx, mut gxz, mut gzx, mut gzz) = (zero, zero, zero, zero);
        let mut visc = zero;
        let mut near_wall = false;
        let (ix, iz) = self.cells.coords_of(a);
        for fluid_block in [true, false] {
            if WALL && !fluid_block {
                break;
            }
            // A plain loop over the ranges: one copy of the body (a closure would be called
            // from several sites, and LLVM stops inlining it once it is this big).
            for k in 0..self.cells.n_spans(ix) {
                let sp = self.cells.span(ix, iz, fluid_block, k);
                // z_a - z_b = (offsets within the cells) + (whole rows between them).
                let row_dz = za + kl.cell * f32x8::splat(sp.drow as f32);
                let cxs = cxa + f32x8::splat(sp.shift as f32);
                let mut j = sp.start;
                while j < sp.end {
                    let rem = sp.end - j;
                    let (dx, dz) = pk.r_ab(xa, cxs, row_dz, kl.cell, j);
                    let r2 = dx * dx + dz * dz;
                    let (f, inside) = kl.f(r2, rem);
                    let gw = (dx * f, dz * f);
                    let rho_b = load(&pk.rho, j);
                    let vol_b = load(&pk.vol, j);
                    let m_b = load(&pk.mass, j);
                    let dv = (vxa - load(&pk.vx, j), vza - load(&pk.vz, j));
                    // The viscous terms see a boundary neighbour's wall-model velocity (and a
                    // boundary particle sees its own).
                    let dvv = if WALL {
                        (wvxa - load(&pk.vx, j), wvza - load(&pk.vz, j))
                    } else if fluid_block {
                        dv
                    } else {
                        (vxa - load(&pk.wvx, j), vza - load(&pk.wvz, j))
                    };
                    let inv_r2_eta2 = one / (r2 + eta2);
                    let vr = dv.0 * dx + dv.1 * dz;
                    let vrv = dvv.0 * dx + dvv.1 * dz;
                    if !WALL {
                        visc = visc.fast_max(inside.select(vr * inv_r2_eta2, zero));
                    }
                    div += continuity::divergence_term(vol_b, dv, gw);
                    // The fluid particle's P_a counts against a boundary particle in full where
                    // the wall is wet (always under DBC or without the dry-wall rule,
                    // SolverConfig::dry_wall_rule), and against a dry one only within
                    // mdbc::DRY_REACH or as fast as mdbc::DRY_REACH_SPEED; the boundary
                    // particle's reaction uses the same share. (With wet = 1 the share is 1
                    // exactly.)
                    let s = if fluid_block && !WALL {
                        pressure::pressure_factor(vol_b, p_a, load(&pk.press, j), inv_rho_a)
                    } else {
                        let wet = if WALL { wet_a } else { load(&pk.wet, j) };
                        let t = (one - (r2 - reach_in) * reach_span)
                            .fast_max(zero)
                            .fast_min(one);
                        let near = t * t * (f32x8::splat(3.0) - t - t);
                        // The pair's relative speed over the reach speed, 0 to 1.
                        let moving =
                            ((dv.0 * dv.0 + dv.1 * dv.1).sqrt() * inv_reach_speed).fast_min(one);
                        // A compressed fluid particle (squeezed between dry walls) feels them.
                        let compressed = if WALL {
                            load(&pk.comp, j)
                        } else {
                            compressed_a
                        };
                        let share = wet + (one - wet) * near.fast_max(moving).fast_max(compressed);
                        if WALL {
                            let p_f = load(&pk.press, j) * share;
                            pressure::pressure_factor(vol_b, p_a, p_f, inv_rho_a)
                        } else {
                            let p_f = p_a * share;
                            pressure::pressure_factor(vol_b, p_f, load(&pk.press, j), inv_rho_a)
                        }
                    };
                    ax -= s * gw.0;
                    az -= s * gw.1;
                    let r_dot_gw = r2 * f;
                    if VISC == VISC_ARTIFICIAL {
                        let s = viscosity::artificial_factor(
                            m_b,
                            avisc,
                            vrv,
                            inv_r2_eta2,
                            rho_a,
                            rho_b,
                        );
                        ax -= s * gw.0;
                        az -= s * gw.1;
                    } else {
                        // Fluid pairs: the pair viscosity of the two particles. Against a
                        // boundary particle the fluid particle's own viscosity (from either
                        // side: a boundary particle sees its fluid neighbour's), for which the
                        // pair form is Lo-Shao's.
                        let nu_b = if WALL || fluid_block {
                            load(&pk.nu, j)
                        } else {
                            nu_a
                        };
                        let nu_x = if WALL { nu_b } else { nu_a };
                        let s = viscosity::pair_laminar_factor(
                            m_b,
                            nu_x,
                            nu_b,
                            r_dot_gw,
                            inv_r2_eta2,
                            rho_a,
                            rho_b,
                            tiny,
                        );
                        ax += s * dvv.0;
                        az += s * dvv.1;
                    }
                    if VISC == VISC_LAMINAR_SPS {
                        let tau = (
                            txx_a + load(&pk.txx, j),
                            txz_a + load(&pk.txz, j),
                            tzz_a + load(&pk.tzz, j),
                        );
                        let (sx, sz) = sps::sps_acc(m_b, tau, gw);
                        ax += sx;
                        az += sz;
                    }
                    if grad && !WALL {
                        let nv = -vol_b;
                        gxx += nv * dvv.0 * gw.0;
                        gxz += nv * dvv.0 * gw.1;
                        gzx += nv * dvv.1 * gw.0;
                        gzz += nv * dvv.1 * gw.1;
                    }
                    if WALL {
                    } else if fluid_block {
                        if DIFF != DIFF_NONE {
                            let same = load(&pk.phase, j).simd_eq(phase_a);
                            let rho_h = if DIFF == DIFF_FOURTAKAS {
                                // z_ab measured against gravity: positive when a is above b.
                                let z_ab = -(dx * gdx + dz * gdz);
                                diffusion::hydrostatic_difference(rho0, k_h, pca.inv_gamma, z_ab)
                            } else {
                                zero
                            };
                            // rho_b - rho_a from the deviations from rho0 (same phase).
                            let drho_ba = load(&pk.drho0, j) - drho0_a;
                            let d = diffusion::diffusion_term(
                                vol_b,
                                drho_ba,
                                rho_h,
                                r_dot_gw,
                                inv_r2_eta2,
                            );
                            diff += same.select(d, zero);
                        }
                    } else if inside.any() {
                        near_wall = true;
                    }
                    j += 8;
                }
            }
        }
        let mut drho = rho_a_s as Real * div.reduce_add() as Real;
        // Under DBC, DualSPHysics drops the diffusion term of a fluid particle next to a wall.
        let use_diff = !(near_wall && self.walls == WallModel::Dbc);
        if !WALL && DIFF != DIFF_NONE && use_diff {
            drho -= 2.0 * self.delta * h * self.c0 * diff.reduce_add() as Real;
        }
        Rates {
            acc: Vector::new(ax.reduce_add() as Real, az.reduce_add() as Real),
            drho,
            grad_v: Tensor {
                xx: gxx.reduce_add() as Real,
                xz: gxz.reduce_add() as Real,
                zx: gzx.reduce_add() as Real,
                zz: gzz.reduce_add() as Real,
            },
            visc: reduce_max(visc) as Real,
        }
    }

    /// DBC: the continuity rate of boundary particle `a` over its fluid neighbours,
    /// d rho_a/dt = rho_a sum_f V_f v_af . grad_a W_af.
    #[inline(always)]
    pub fn wall_continuity(&self, a: usize) -> Rates {
        let pk = self.packed;
        let kl = KernelLanes::new(self.h, self.cells.cell);
        let xa = f32x8::splat(pk.xl[a]);
        let za = f32x8::splat(pk.zl[a]);
        let cxa = f32x8::splat(pk.cx[a]);
        let vxa = f32x8::splat(pk.vx[a]);
        let vza = f32x8::splat(pk.vz[a]);
        let mut div = f32x8::ZERO;
        let (ix, iz) = self.cells.coords_of(a);
        self.cells.for_each_span(ix, iz, true, |sp| {
            let row_dz = za + kl.cell * f32x8::splat(sp.drow as f32);
            let cxs = cxa + f32x8::splat(sp.shift as f32);
            let mut j = sp.start;
            while j < sp.end {
                let (dx, dz) = pk.r_ab(xa, cxs, row_dz, kl.cell, j);
                let (f, _) = kl.f(dx * dx + dz * dz, sp.end - j);
                let dv = (vxa - load(&pk.vx, j), vza - load(&pk.vz, j));
                div += continuity::divergence_term(load(&pk.vol, j), dv, (dx * f, dz * f));
                j += 8;
            }
        });
        Rates {
            drho: pk.rho[a] as Real * div.reduce_add() as Real,
            ..Rates::default()
        }
    }

    /// The concentration gradient sum_b V_b grad W (1/m) and the position divergence
    /// -sum_b V_b r . grad W (-; 2 inside a 2D fluid, about 1 at a flat free surface) at the
    /// point `g` (m) of the packed state, over fluid and boundary particles: what particle
    /// shifting needs at a fluid particle's own position (`shifting.rs`). Zeros outside the grid.
    pub fn concentration(&self, g: Vector) -> (Vector, Real) {
        let pk = self.packed;
        let (mut gx, mut gz, mut div) = (f32x8::ZERO, f32x8::ZERO, f32x8::ZERO);
        for fluid in [true, false] {
            self.around(g, fluid, |j, dx, dz, _, fw| {
                let vf = load(&pk.vol, j) * fw;
                gx += vf * dx;
                gz += vf * dz;
                div -= vf * (dx * dx + dz * dz);
            });
        }
        (
            Vector::new(gx.reduce_add() as Real, gz.reduce_add() as Real),
            div.reduce_add() as Real,
        )
    }

    /// XSPH's sum sum_b m_b / rho_ab (v_b - v_a) W_ab (m/s) over the fluid particles b around
    /// fluid particle `i` at its position `g` (m) of the packed state, rho_ab = (rho_a + rho_b)/2
    /// (Monaghan 1989): how far the kernel-smoothed velocity there differs from the particle's
    /// own, before the coefficient epsilon. Zero outside the grid.
    pub fn xsph(&self, g: Vector, i: usize) -> Vector {
        let pk = self.packed;
        let (vxa, vza) = (f32x8::splat(pk.vx[i]), f32x8::splat(pk.vz[i]));
        let rho_a = f32x8::splat(pk.rho[i]);
        let two = f32x8::splat(2.0);
        let (mut sx, mut sz) = (f32x8::ZERO, f32x8::ZERO);
        self.fluid_around(g, |j, _, _, w, _| {
            let f = two * load(&pk.mass, j) * w / (rho_a + load(&pk.rho, j));
            sx += f * (load(&pk.vx, j) - vxa);
            sz += f * (load(&pk.vz, j) - vza);
        });
        Vector::new(sx.reduce_add() as Real, sz.reduce_add() as Real)
    }

    /// Calls `f(j, dx, dz, w, fw)` for every eight fluid candidates from index `j` around the
    /// point `g` (m): (dx, dz) = g - r_j, w = W(|g - r_j|) and fw = F(|g - r_j|) (grad W = r F),
    /// both zero in lanes outside the support. Returns false (and calls nothing) where `g` lies
    /// outside the grid.
    #[inline(always)]
    fn fluid_around<F>(&self, g: Vector, f: F) -> bool
    where
        F: FnMut(usize, f32x8, f32x8, f32x8, f32x8),
    {
        self.around(g, true, f)
    }

    /// [`Self::fluid_around`] over the fluid (`fluid` true) or the boundary particles.
    #[inline(always)]
    fn around<F>(&self, g: Vector, fluid: bool, mut f: F) -> bool
    where
        F: FnMut(usize, f32x8, f32x8, f32x8, f32x8),
    {
        let cells = self.cells;
        let g = Vector::new(cells.wrap_x(g.x), g.y);
        let Some((ix, iz)) = cells.cell_coords(g) else {
            return false;
        };
        let pk = self.packed;
        let kl = KernelLanes::new(self.h, cells.cell);
        let c = cells.cell;
        let xa = f32x8::splat((g.x - (cells.origin.x + ix as Real * c)) as f32);
        let za = f32x8::splat((g.y - (cells.origin.y + iz as Real * c)) as f32);
        let cxa = f32x8::splat(ix as f32);
        let zero = f32x8::ZERO;
        let wfac = f32x8::splat(kl.alpha_d);
        let two_inv_h = f32x8::splat((2.0 / self.h) as f32);
        cells.for_each_span(ix, iz, fluid, |sp| {
            let row_dz = za + kl.cell * f32x8::splat(sp.drow as f32);
            let cxs = cxa + f32x8::splat(sp.shift as f32);
            let mut j = sp.start;
            while j < sp.end {
                let (dx, dz) = pk.r_ab(xa, cxs, row_dz, kl.cell, j);
                let r2 = dx * dx + dz * dz;
                let (fw, inside) = kl.f(r2, sp.end - j);
                let r = r2.sqrt();
                let t = (f32x8::ONE - r * kl.half_inv_h).fast_max(zero);
                let t2 = t * t;
                let w = inside.select(wfac * t2 * t2 * (f32x8::ONE + r * two_inv_h), zero);
                f(j, dx, dz, w, fw);
                j += 8;
            }
        });
        true
    }

    /// The Shepard average sum_f V_f W tau_f / sum_f V_f W of the fluid's packed stresses at the
    /// point `g` (m); zero where no fluid particle is within the support.
    pub fn shepard_stress(&self, g: Vector) -> SymTensor {
        let pk = self.packed;
        let zero = f32x8::ZERO;
        let (mut sw, mut sxx, mut sxz, mut szz) = (zero, zero, zero, zero);
        self.fluid_around(g, |j, _, _, w, _| {
            let vw = load(&pk.vol, j) * w;
            sw += vw;
            sxx += vw * load(&pk.txx, j);
            sxz += vw * load(&pk.txz, j);
            szz += vw * load(&pk.tzz, j);
        });
        let w = sw.reduce_add() as Real;
        if w <= 0.0 {
            return SymTensor::ZERO;
        }
        SymTensor {
            xx: sxx.reduce_add() as Real / w,
            xz: sxz.reduce_add() as Real / w,
            zz: szz.reduce_add() as Real / w,
        }
    }

    /// The solid fraction at the point `g` (m): the Shepard sum sum_b V_b W over the boundary
    /// particles (-), about 0.5 at a flat wall's face, 0 a kernel's reach from any wall; 0
    /// where `g` lies outside the grid.
    pub fn solid_shepard(&self, g: Vector) -> Real {
        let pk = self.packed;
        let mut sw = f32x8::ZERO;
        self.around(g, false, |j, _, _, w, _| {
            sw += load(&pk.vol, j) * w;
        });
        sw.reduce_add() as Real
    }

    /// The mDBC kernel sums at the point `g` (m) over the fluid particles (see
    /// [`crate::boundary::mdbc`]); zero sums where `g` lies outside the grid.
    pub fn ghost_sums(&self, g: Vector) -> GhostSums {
        let pk = self.packed;
        let zero = f32x8::ZERO;
        let mut m = [[zero; 3]; 3];
        let mut rhs = [zero; 3];
        let (mut svx, mut svz) = (zero, zero);
        // (dx, dz) = r_g - r_f; gradients are with respect to r_g.
        let inside = self.fluid_around(g, |j, dx, dz, w, f| {
            let vol = load(&pk.vol, j);
            let fv = load(&pk.drho0, j);
            let rows = [vol * w, vol * dx * f, vol * dz * f];
            for k in 0..3 {
                m[k][0] += rows[k];
                m[k][1] -= rows[k] * dx;
                m[k][2] -= rows[k] * dz;
                rhs[k] += rows[k] * fv;
            }
            svx += rows[0] * load(&pk.vx, j);
            svz += rows[0] * load(&pk.vz, j);
        });
        if !inside {
            return GhostSums::default();
        }
        let red = |v: f32x8| v.reduce_add() as Real;
        GhostSums {
            m: m.map(|row| row.map(red)),
            rhs: rhs.map(red),
            vel: Vector::new(red(svx), red(svz)),
        }
    }
}

/// Fills `out` with the rates of every particle (boundary first, then fluid).
pub fn compute_rates(
    ctx: &Context,
    n_bound: usize,
    n: usize,
    visc: u8,
    diff: u8,
    out: &mut Vec<Rates>,
) {
    // Boundary particles need only their continuity rate, and only under DBC; their forces are
    // computed on demand ([`boundary_accelerations`]).
    let dbc = ctx.walls == WallModel::Dbc;
    macro_rules! run {
        ($v:expr, $d:expr) => {
            (0..n)
                .into_par_iter()
                .with_min_len(256)
                .map(|i| {
                    if i >= n_bound {
                        ctx.particle::<$v, $d, false>(i)
                    } else if dbc {
                        ctx.wall_continuity(i)
                    } else {
                        Rates::default()
                    }
                })
                .collect_into_vec(out)
        };
    }
    match (visc, diff) {
        (VISC_ARTIFICIAL, DIFF_NONE) => run!(VISC_ARTIFICIAL, DIFF_NONE),
        (VISC_ARTIFICIAL, DIFF_MOLTENI) => run!(VISC_ARTIFICIAL, DIFF_MOLTENI),
        (VISC_ARTIFICIAL, _) => run!(VISC_ARTIFICIAL, DIFF_FOURTAKAS),
        (VISC_LAMINAR, DIFF_NONE) => run!(VISC_LAMINAR, DIFF_NONE),
        (VISC_LAMINAR, DIFF_MOLTENI) => run!(VISC_LAMINAR, DIFF_MOLTENI),
        (VISC_LAMINAR, _) => run!(VISC_LAMINAR, DIFF_FOURTAKAS),
        (_, DIFF_NONE) => run!(VISC_LAMINAR_SPS, DIFF_NONE),
        (_, DIFF_MOLTENI) => run!(VISC_LAMINAR_SPS, DIFF_MOLTENI),
        _ => run!(VISC_LAMINAR_SPS, DIFF_FOURTAKAS),
    }
}

/// The acceleration (without gravity) the fluid gives each boundary particle in `idx`, from the
/// packed state: pressure and viscous terms as the fluid sees them, so that m_b times it is the
/// exact reaction.
pub fn boundary_accelerations(ctx: &Context, idx: &[usize], visc: u8) -> Vec<Vector> {
    let run = |f: &(dyn Fn(usize) -> Rates + Sync)| -> Vec<Vector> {
        idx.par_iter().with_min_len(64).map(|&i| f(i).acc).collect()
    };
    match visc {
        VISC_ARTIFICIAL => run(&|i| ctx.particle::<VISC_ARTIFICIAL, DIFF_NONE, true>(i)),
        VISC_LAMINAR => run(&|i| ctx.particle::<VISC_LAMINAR, DIFF_NONE, true>(i)),
        _ => run(&|i| ctx.particle::<VISC_LAMINAR_SPS, DIFF_NONE, true>(i)),
    }
}
