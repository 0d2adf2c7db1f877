//! Neighbour search: a uniform cell list rebuilt by counting sort.
//!
//! Cells are squares of side 2h (the kernel support), numbered row by row over the domain. After
//! [`CellList::rebuild`] the particles of each block (boundary, fluid) are stored in cell order, so
//! the three cells of one row of a 3x3 neighbourhood are one contiguous index range: a neighbour
//! query scans three ranges per block. The sort is stable, so the result depends only on the
//! particles' order and positions, never on the thread count.
//!
//! Periodic in x: the domain's width is split into a whole number of cells (each at least the
//! requested size), and the first and last columns are neighbours of each other. A query in an
//! edge column then gets two ranges per row, the far one with a column shift that the caller adds
//! to its own column when it forms r_a - r_b, so that r_ab is the distance to the nearest image.

use crate::math::{Aabb, Real, Vector};
use crate::particles::{permute_vec, Particles, PermuteScratch};

/// A uniform grid of cells over the domain, with the start index of every cell per block.
#[derive(Clone, Debug)]
pub struct CellList {
    /// Lower-left corner of the grid (m).
    pub origin: Vector,
    /// Cell side (m).
    pub cell: Real,
    /// Cells in x and z.
    pub nx: usize,
    /// Cells in z.
    pub nz: usize,
    inv_cell: Real,
    /// Period in x (m) when the domain is periodic in x.
    period_x: Option<Real>,
    /// `bound_start[c]..bound_start[c+1]` are the boundary particles in cell c.
    bound_start: Vec<u32>,
    /// `fluid_start[c]..fluid_start[c+1]` are the fluid particles in cell c (absolute indices).
    fluid_start: Vec<u32>,
    /// Cell of every particle, in the current order.
    pub cell_of: Vec<u32>,
    counts: Vec<u32>,
    cell_buf: Vec<u32>,
    perm: Vec<u32>,
    scratch: PermuteScratch,
}

/// One contiguous range of candidate neighbours, all in one row of cells.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Span {
    /// First particle index.
    pub start: usize,
    /// One past the last particle index.
    pub end: usize,
    /// The query's cell row minus the candidates' row (-1, 0 or 1).
    pub drow: i32,
    /// Columns to add to the query's column when differencing with these candidates (a whole
    /// period's worth of columns for periodic images, else 0).
    pub shift: i32,
}

/// The candidate ranges of one neighbour query (at most six).
#[derive(Clone, Copy, Debug)]
pub struct Spans {
    items: [Span; 6],
    len: usize,
}

impl Spans {
    /// The ranges, in a fixed order.
    #[inline(always)]
    pub fn as_slice(&self) -> &[Span] {
        &self.items[..self.len]
    }
}

/// A particle outside the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutOfDomain {
    /// Current index of the particle.
    pub index: usize,
    /// Its position (m).
    pub pos: Vector,
}

impl CellList {
    /// A grid over `domain` with cells of side at least `cell` (m), plus one empty border cell on
    /// every side so that a 3x3 neighbourhood never needs clamping. With `periodic_x` the
    /// domain's width must hold at least three cells (see [`CellList::min_periodic_width`]); the
    /// cells are then widened so that a whole number of them spans it.
    pub fn new(domain: Aabb, cell: Real, periodic_x: bool) -> Self {
        let size = domain.size();
        let (cell, period_x) = if periodic_x {
            let cols = ((size.x / cell).floor()).max(1.0);
            debug_assert!(cols >= 3.0, "periodic domain narrower than three cells");
            (size.x / cols, Some(size.x))
        } else {
            (cell, None)
        };
        let nx = if periodic_x {
            (size.x / cell).round() as usize + 2
        } else {
            ((size.x / cell).ceil() as usize).max(1) + 2
        };
        let nz = ((size.y / cell).ceil() as usize).max(1) + 2;
        let nc = nx * nz;
        CellList {
            origin: domain.min - Vector::splat(cell),
            cell,
            nx,
            nz,
            inv_cell: 1.0 / cell,
            period_x,
            bound_start: vec![0; nc + 1],
            fluid_start: vec![0; nc + 1],
            cell_of: Vec::new(),
            counts: vec![0; nc + 1],
            cell_buf: Vec::new(),
            perm: Vec::new(),
            scratch: PermuteScratch::default(),
        }
    }

    /// The narrowest domain (m) that can be periodic in x with cells of side `cell`: three cells,
    /// so that a particle never meets the same neighbour twice.
    pub fn min_periodic_width(cell: Real) -> Real {
        3.0 * cell
    }

    /// The period in x (m), if the domain is periodic in x.
    pub fn period_x(&self) -> Option<Real> {
        self.period_x
    }

    /// The nearest periodic image of a separation vector `d` (m): unchanged unless periodic.
    #[inline]
    pub fn min_image(&self, mut d: Vector) -> Vector {
        if let Some(l) = self.period_x {
            d.x -= l * (d.x / l).round();
        }
        d
    }

    /// `x` moved by whole periods into the domain's x range [min, max) (m); unchanged unless
    /// periodic.
    #[inline]
    pub fn wrap_x(&self, x: Real) -> Real {
        match self.period_x {
            Some(l) => {
                let lo = self.origin.x + self.cell;
                let mut w = x - l * ((x - lo) / l).floor();
                if w >= lo + l || w < lo {
                    w = lo;
                }
                w
            }
            None => x,
        }
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.nx * self.nz
    }

    /// Cell coordinates of a point, or None outside the grid's interior (the border cells stay
    /// empty).
    #[inline]
    pub fn cell_coords(&self, p: Vector) -> Option<(usize, usize)> {
        let fx = (p.x - self.origin.x) * self.inv_cell;
        let fz = (p.y - self.origin.y) * self.inv_cell;
        // `!(x >= 1)` also rejects NaN.
        if !(fx >= 1.0 && fz >= 1.0) {
            return None;
        }
        let (ix, iz) = (fx as usize, fz as usize);
        if ix >= self.nx - 1 || iz >= self.nz - 1 {
            return None;
        }
        Some((ix, iz))
    }

    /// Sorts the particles by cell (stable counting sort, each block separately) and records the
    /// cell ranges. Fails, changing nothing, if a particle is outside the grid or not finite.
    pub fn rebuild(&mut self, p: &mut Particles) -> Result<(), OutOfDomain> {
        let n = p.len();
        let nb = p.n_bound;
        self.cell_of.resize(n, 0);
        for i in 0..n {
            match self.cell_coords(p.pos[i]) {
                Some((ix, iz)) => self.cell_of[i] = (iz * self.nx + ix) as u32,
                None => {
                    return Err(OutOfDomain {
                        index: i,
                        pos: p.pos[i],
                    })
                }
            }
        }
        self.perm.resize(n, 0);
        let nc = self.n_cells();
        for (range, is_bound) in [(0..nb, true), (nb..n, false)] {
            self.counts.iter_mut().for_each(|c| *c = 0);
            for i in range.clone() {
                self.counts[self.cell_of[i] as usize + 1] += 1;
            }
            let start = if is_bound {
                &mut self.bound_start
            } else {
                &mut self.fluid_start
            };
            start[0] = range.start as u32;
            for c in 0..nc {
                start[c + 1] = start[c] + self.counts[c + 1];
            }
            // Reuse counts as the running insertion offset.
            self.counts[..nc].copy_from_slice(&start[..nc]);
            for i in range {
                let c = self.cell_of[i] as usize;
                self.perm[self.counts[c] as usize] = i as u32;
                self.counts[c] += 1;
            }
        }
        p.permute(&self.perm, &mut self.scratch);
        permute_vec(&mut self.cell_of, &self.perm, &mut self.cell_buf);
        Ok(())
    }

    /// The permutation applied by the last [`CellList::rebuild`]: new index i held old `perm()[i]`.
    /// Callers with per-particle arrays of their own reorder them with it.
    pub fn perm(&self) -> &[u32] {
        &self.perm
    }

    /// The candidate neighbours among `block` particles (boundary or fluid) in the 3x3 cells
    /// around the interior cell `(ix, iz)`: one contiguous range per row, or two per row for an
    /// edge column of a periodic grid.
    #[inline(always)]
    pub fn spans(&self, ix: usize, iz: usize, fluid: bool) -> Spans {
        let mut out = Spans {
            items: [Span::default(); 6],
            len: 0,
        };
        self.for_each_span(ix, iz, fluid, |sp| {
            out.items[out.len] = sp;
            out.len += 1;
        });
        out
    }

    /// Calls `f` with each range of [`CellList::spans`], in the same order, without building the
    /// list. For small bodies (the DBC wall continuity, the mDBC ghost sums); the fluid loop walks
    /// `spans` instead, because LLVM does not inline a closure as large as it into the seven call
    /// sites here.
    #[inline(always)]
    pub fn for_each_span<F: FnMut(Span)>(&self, ix: usize, iz: usize, fluid: bool, mut f: F) {
        let start = if fluid {
            &self.fluid_start
        } else {
            &self.bound_start
        };
        debug_assert!(ix >= 1 && iz >= 1 && ix + 1 < self.nx && iz + 1 < self.nz);
        let nx = self.nx;
        let nxi = nx - 2;
        let span = |c0: usize, c1: usize, drow: i32, shift: i32| Span {
            start: start[c0] as usize,
            end: start[c1] as usize,
            drow,
            shift,
        };
        if self.period_x.is_none() || (ix != 1 && ix != nxi) {
            let c = (iz - 1) * nx + ix - 1;
            f(span(c, c + 3, 1, 0));
            f(span(c + nx, c + nx + 3, 0, 0));
            f(span(c + 2 * nx, c + 2 * nx + 3, -1, 0));
            return;
        }
        for k in 0..3 {
            let base = (iz - 1 + k) * nx;
            let drow = 1 - k as i32;
            if ix == 1 {
                f(span(base + nxi, base + nxi + 1, drow, nxi as i32));
                f(span(base + 1, base + 3, drow, 0));
            } else {
                f(span(base + nxi - 1, base + nxi + 1, drow, 0));
                f(span(base + 1, base + 2, drow, -(nxi as i32)));
            }
        }
    }

    /// Cell coordinates of particle `i` (valid after `rebuild`).
    #[inline(always)]
    pub fn coords_of(&self, i: usize) -> (usize, usize) {
        let c = self.cell_of[i] as usize;
        (c % self.nx, c / self.nx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::{Kind, ParticleInit};

    fn init(x: Real, z: Real, kind: Kind) -> ParticleInit {
        ParticleInit {
            pos: Vector::new(x, z),
            vel: Vector::ZERO,
            rho: 1000.0,
            mass: 1.0,
            phase: 0,
            kind,
            ghost: Vector::ZERO,
            object: if kind == Kind::Wall {
                0
            } else {
                crate::particles::NO_OBJECT
            },
        }
    }

    /// Every pair closer than the cell size is found by the 3x3 scan, compared with brute force.
    #[test]
    fn finds_all_pairs_within_support() {
        let mut bound = vec![];
        let mut fluid = vec![];
        let mut s: u64 = 12345;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as Real / (1u64 << 53) as Real
        };
        for i in 0..600 {
            let q = init(
                rnd() * 2.0,
                rnd(),
                if i % 5 == 0 { Kind::Wall } else { Kind::Fluid },
            );
            if q.kind == Kind::Wall {
                bound.push(q)
            } else {
                fluid.push(q)
            }
        }
        let mut p = Particles::new(&bound, &fluid);
        let cell = 0.1;
        let mut cl = CellList::new(Aabb::new(Vector::ZERO, Vector::new(2.0, 1.0)), cell, false);
        cl.rebuild(&mut p).unwrap();
        assert_eq!(p.n_bound, bound.len());
        assert!(p.kind[..p.n_bound].iter().all(|&k| k == Kind::Wall));
        for a in 0..p.len() {
            let (ix, iz) = cl.coords_of(a);
            let mut found = vec![];
            for fl in [false, true] {
                for sp in cl.spans(ix, iz, fl).as_slice() {
                    assert_eq!(sp.shift, 0);
                    for b in sp.start..sp.end {
                        if (p.pos[a] - p.pos[b]).length() < cell {
                            found.push(b);
                        }
                    }
                }
            }
            found.sort();
            let brute: Vec<usize> = (0..p.len())
                .filter(|&b| (p.pos[a] - p.pos[b]).length() < cell)
                .collect();
            assert_eq!(found, brute);
        }
        // Outside the grid: an error, not a panic.
        p.pos[3] = Vector::new(5.0, 0.5);
        assert!(cl.rebuild(&mut p).is_err());
        p.pos[3] = Vector::new(Real::NAN, 0.5);
        assert!(cl.rebuild(&mut p).is_err());
    }

    /// Periodic in x: the spans, with their column shifts, find exactly the pairs whose nearest
    /// periodic image is closer than a cell, compared with brute force; wrap_x lands in range.
    #[test]
    fn periodic_spans_find_nearest_images() {
        let mut s: u64 = 99;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as Real / (1u64 << 53) as Real
        };
        let fluid: Vec<ParticleInit> = (0..400).map(|_| init(rnd(), rnd(), Kind::Fluid)).collect();
        let mut p = Particles::new(&[], &fluid);
        let mut cl = CellList::new(Aabb::new(Vector::ZERO, Vector::ONE), 0.15, true);
        assert!((cl.cell - 1.0 / 6.0).abs() < 1e-12);
        cl.rebuild(&mut p).unwrap();
        let l = cl.period_x().unwrap();
        for a in 0..p.len() {
            let (ix, iz) = cl.coords_of(a);
            let mut found = vec![];
            for sp in cl.spans(ix, iz, true).as_slice() {
                for b in sp.start..sp.end {
                    let d = p.pos[a] - p.pos[b] + Vector::new(sp.shift as Real * cl.cell, 0.0);
                    if d.length() < cl.cell {
                        assert!((d - cl.min_image(p.pos[a] - p.pos[b])).length() < 1e-12);
                        found.push(b);
                    }
                }
            }
            found.sort();
            let brute: Vec<usize> = (0..p.len())
                .filter(|&b| cl.min_image(p.pos[a] - p.pos[b]).length() < cl.cell)
                .collect();
            assert_eq!(found, brute, "particle {a}");
        }
        for x in [-0.25, 0.0, 0.5, 1.0, 1.75, -1e-17] {
            let w = cl.wrap_x(x);
            assert!((0.0..l).contains(&w), "{x} -> {w}");
            assert!(((w - x) / l - ((w - x) / l).round()).abs() < 1e-12);
        }
    }
}
