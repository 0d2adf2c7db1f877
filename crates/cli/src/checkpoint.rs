//! Checkpoints: the complete solver state plus the run's bookkeeping in one binary file,
//! written atomically, so that `--resume` continues bit for bit.
//!
//! Layout (little-endian): magic `BOOMSPH\0`, format version u32, metadata length u64 and JSON
//! text, then time f64, step u64, dt_next f64, n u64, n_bound u64, and per particle in the
//! current order: pos (2 f64), vel (2 f64), rho f64, mass f64, phase u8, kind u8, id u32,
//! sps_tau (3 f64), nu f64; then per boundary particle: ghost offset (2 f64), object u16; then
//! the number of rigid bodies u64 and per body: centre (2 f64), angle f64, velocity (2 f64),
//! angular velocity f64.

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use sph::math::{SymTensor, Vector};
use sph::particles::{Kind, Particles};
use sph::solver::SolverState;
use std::path::Path;

const MAGIC: &[u8; 8] = b"BOOMSPH\0";
const VERSION: u32 = 4;

/// The run's bookkeeping saved with the state.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
pub struct RunMeta {
    /// Index of the next particle file.
    pub next_frame: u64,
    /// Time of the next output (s).
    pub next_output: f64,
    /// Frames written so far: (time, file relative to the run folder).
    pub frames: Vec<(f64, String)>,
    /// Data rows in gauges.csv so far.
    pub gauge_rows: u64,
    /// Wall-clock seconds spent so far.
    pub wall_s: f64,
    /// Largest fluid speed seen at any output so far (m/s).
    #[serde(default)]
    pub max_speed: f64,
    /// Time of the next gauges.csv row when gauges have their own interval (s).
    #[serde(default)]
    pub next_gauge: f64,
    /// Data rows in forces.csv so far.
    #[serde(default)]
    pub force_rows: u64,
    /// The bodies whose mass was taken from settling (`settled_mass`), applied again on resume.
    #[serde(default)]
    pub settled_masses: Vec<SettledMass>,
    /// The builds (`boomsph::BUILD`) that advanced the run, in order: one unless it was
    /// resumed by another build (empty in checkpoints written before builds were recorded).
    #[serde(default)]
    pub builds: Vec<String>,
}

/// A body's mass taken from settling.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
pub struct SettledMass {
    /// The body's index in the solver's configuration.
    pub body: usize,
    /// Its name.
    pub name: String,
    /// The mass the case gave it (kg/m).
    pub case_mass: f64,
    /// The mass from settling: the held body's mean vertical fluid load over g (kg/m).
    pub mass: f64,
    /// Its moment of inertia, the case's scaled by mass / case_mass (kg m^2/m).
    pub inertia: f64,
}

fn put_f64(b: &mut Vec<u8>, x: f64) {
    b.extend_from_slice(&x.to_le_bytes());
}

/// Serialises a state and its metadata.
pub fn to_bytes(state: &SolverState, meta: &RunMeta) -> Vec<u8> {
    let p = &state.particles;
    let mut b = Vec::with_capacity(64 + p.len() * 90);
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&VERSION.to_le_bytes());
    let m = serde_json::to_vec(meta).expect("metadata serialises");
    b.extend_from_slice(&(m.len() as u64).to_le_bytes());
    b.extend_from_slice(&m);
    put_f64(&mut b, state.time);
    b.extend_from_slice(&state.step.to_le_bytes());
    put_f64(&mut b, state.dt_next);
    b.extend_from_slice(&(p.len() as u64).to_le_bytes());
    b.extend_from_slice(&(p.n_bound as u64).to_le_bytes());
    for i in 0..p.len() {
        put_f64(&mut b, p.pos[i].x);
        put_f64(&mut b, p.pos[i].y);
        put_f64(&mut b, p.vel[i].x);
        put_f64(&mut b, p.vel[i].y);
        put_f64(&mut b, p.rho[i]);
        put_f64(&mut b, p.mass[i]);
        b.push(p.phase[i]);
        b.push(p.kind[i].code());
        b.extend_from_slice(&p.id[i].to_le_bytes());
        put_f64(&mut b, p.sps_tau[i].xx);
        put_f64(&mut b, p.sps_tau[i].xz);
        put_f64(&mut b, p.sps_tau[i].zz);
        put_f64(&mut b, p.nu[i]);
    }
    for i in 0..p.n_bound {
        put_f64(&mut b, p.ghost[i].x);
        put_f64(&mut b, p.ghost[i].y);
        b.extend_from_slice(&p.object[i].to_le_bytes());
    }
    b.extend_from_slice(&(state.bodies.len() as u64).to_le_bytes());
    for s in &state.bodies {
        for x in [s.center.x, s.center.y, s.angle, s.vel.x, s.vel.y, s.omega] {
            put_f64(&mut b, x);
        }
    }
    b
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8]> {
        if self.at + n > self.b.len() {
            bail!("the checkpoint is truncated");
        }
        let s = &self.b[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
}

/// Reads a checkpoint back.
pub fn from_bytes(b: &[u8]) -> Result<(SolverState, RunMeta)> {
    let mut r = Reader { b, at: 0 };
    if r.take(8)? != MAGIC {
        bail!("not a boomsph checkpoint");
    }
    let ver = u32::from_le_bytes(r.take(4)?.try_into().expect("4 bytes"));
    if ver != VERSION {
        bail!("checkpoint format version {ver}, this program reads version {VERSION}");
    }
    let ml = r.u64()? as usize;
    let meta: RunMeta = serde_json::from_slice(r.take(ml)?).context("checkpoint metadata")?;
    let time = r.f64()?;
    let step = r.u64()?;
    let dt_next = r.f64()?;
    let n = r.u64()? as usize;
    let n_bound = r.u64()? as usize;
    // 86 bytes per particle (104 for boundary particles) follow the header.
    if n_bound > n || n > b.len() / 86 {
        bail!("the checkpoint's particle counts are inconsistent");
    }
    let mut p = Particles {
        n_bound,
        ..Default::default()
    };
    for _ in 0..n {
        p.pos.push(Vector::new(r.f64()?, r.f64()?));
        p.vel.push(Vector::new(r.f64()?, r.f64()?));
        p.rho.push(r.f64()?);
        p.mass.push(r.f64()?);
        let pk = r.take(2)?;
        p.phase.push(pk[0]);
        p.kind.push(match pk[1] {
            0 => Kind::Fluid,
            1 => Kind::Wall,
            2 => Kind::Body,
            k => bail!("unknown particle kind {k} in the checkpoint"),
        });
        p.id.push(u32::from_le_bytes(r.take(4)?.try_into().expect("4 bytes")));
        p.sps_tau.push(SymTensor {
            xx: r.f64()?,
            xz: r.f64()?,
            zz: r.f64()?,
        });
        p.nu.push(r.f64()?);
    }
    for _ in 0..n_bound {
        p.ghost.push(Vector::new(r.f64()?, r.f64()?));
        p.object
            .push(u16::from_le_bytes(r.take(2)?.try_into().expect("2 bytes")));
    }
    let nbodies = r.u64()? as usize;
    if nbodies > b.len() / 48 {
        bail!("the checkpoint's body count is inconsistent");
    }
    let mut bodies = Vec::with_capacity(nbodies);
    for _ in 0..nbodies {
        bodies.push(sph::bodies::BodyState {
            center: Vector::new(r.f64()?, r.f64()?),
            angle: r.f64()?,
            vel: Vector::new(r.f64()?, r.f64()?),
            omega: r.f64()?,
        });
    }
    Ok((
        SolverState {
            time,
            step,
            dt_next,
            particles: p,
            bodies,
        },
        meta,
    ))
}

/// Reads `dir/state.bin`.
pub fn load(dir: &Path) -> Result<(SolverState, RunMeta)> {
    let path = dir.join("state.bin");
    let b = std::fs::read(&path)
        .with_context(|| format!("cannot read the checkpoint {}", path.display()))?;
    from_bytes(&b).with_context(|| format!("{}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph::particles::ParticleInit;

    #[test]
    fn round_trip_is_exact() {
        let q = |x: f64, k| ParticleInit {
            pos: Vector::new(x, 0.1 / 3.0),
            vel: Vector::new(1.0 / 7.0, -2.0),
            rho: 1000.0 + x,
            mass: 0.4,
            phase: 1,
            kind: k,
            ghost: Vector::new(0.0, 0.01 / 3.0),
            object: if k != Kind::Fluid {
                2
            } else {
                sph::particles::NO_OBJECT
            },
        };
        let mut p = Particles::new(
            &[q(0.1, Kind::Wall), q(0.15, Kind::Body)],
            &[q(0.2, Kind::Fluid), q(0.3, Kind::Fluid)],
        );
        p.sps_tau[2].xz = 1e-9;
        let s = SolverState {
            time: 0.123,
            step: 77,
            dt_next: 1e-5,
            particles: p,
            bodies: vec![sph::bodies::BodyState {
                center: Vector::new(0.3, 0.1 / 7.0),
                angle: 1e-3 / 3.0,
                vel: Vector::new(0.3, -1.0 / 9.0),
                omega: 0.01,
            }],
        };
        let m = RunMeta {
            next_frame: 3,
            next_output: 0.2,
            frames: vec![(0.0, "parts/part_0000.vtp".into())],
            gauge_rows: 3,
            wall_s: 1.5,
            max_speed: 0.25,
            next_gauge: 0.01,
            force_rows: 3,
            settled_masses: vec![SettledMass {
                body: 0,
                name: "box".into(),
                case_mass: 30.0,
                mass: 30.0 + 1.0 / 3.0,
                inertia: 0.1 / 3.0,
            }],
            builds: vec!["0123456789ab".into(), crate::BUILD.into()],
        };
        let (s2, m2) = from_bytes(&to_bytes(&s, &m)).unwrap();
        assert_eq!(s, s2);
        assert_eq!(m, m2);
        let b = to_bytes(&s, &m);
        assert!(from_bytes(&b[..b.len() - 3]).is_err());
        assert!(from_bytes(b"nonsense").is_err());
    }
}
