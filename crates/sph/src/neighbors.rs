//! Neighbour search: a uniform cell list rebuilt by counting sort.
//!
//! Cells are squares of side support / `reach` (the kernel support is 2h), numbered row by row over
//! the domain. After [`CellList::rebuild`] the particles of each block (boundary, fluid) are stored
//! in cell order, so the 2 reach + 1 cells of one row of a neighbourhood are one contiguous index
//! range: a neighbour query scans 2 reach + 1 ranges per block. With reach 1 (cells of side 2h, a
//! 3x3 neighbourhood) a query's candidates cover 36 h^2 around a support of area 12.6 h^2; with
//! reach 2 (cells of side h, 5x5) 25 h^2, so about 30% fewer candidates for two more ranges. The
//! sort is stable, so the result depends only on the particles' order and positions, never on the
//! thread count.
//!
//! Periodic in x: the domain's width is split into a whole number of cells (each at least the
//! requested size), and the first and last columns are neighbours of each other. A query near an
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
    /// Cells in x (the interior and `reach` border columns on each side).
    pub nx: usize,
    /// Cells in z.
    pub nz: usize,
    inv_cell: Real,
    /// Cells scanned on each side of a query's cell (1 or 2); also the width of the empty border.
    reach: usize,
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
    /// The boundary block's size when it was last sorted (None before the first rebuild).
    bound_sorted: Option<usize>,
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
    /// The query's cell row minus the candidates' row (-reach to reach).
    pub drow: i32,
    /// Columns to add to the query's column when differencing with these candidates (a whole
    /// period's worth of columns for periodic images, else 0).
    pub shift: i32,
}

/// Most ranges of one neighbour query: two per row (periodic edges), five rows.
const MAX_SPANS: usize = 10;

/// The candidate ranges of one neighbour query (at most ten).
#[derive(Clone, Copy, Debug)]
pub struct Spans {
    items: [Span; MAX_SPANS],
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
    /// A grid over `domain` with cells of side at least `support / reach` (m), so that every
    /// pair closer than `support` lies within `reach` cells of each other in x and z, plus `reach`
    /// empty border cells on every side so that a neighbourhood never needs clamping. `reach` is
    /// 1 or 2. With `periodic_x` the domain's width must be at least
    /// [`CellList::min_periodic_width`]; the cells are then widened so that a whole number of them
    /// spans it.
    pub fn new(domain: Aabb, support: Real, reach: usize, periodic_x: bool) -> Self {
        assert!(
            (1..=2).contains(&reach),
            "cell list reach {reach} is not 1 or 2"
        );
        let size = domain.size();
        let cell = support / reach as Real;
        let (cell, period_x) = if periodic_x {
            let cols = ((size.x / cell).floor()).max(1.0);
            debug_assert!(
                cols >= (2 * reach + 1) as Real,
                "periodic domain narrower than 2 reach + 1 cells"
            );
            (size.x / cols, Some(size.x))
        } else {
            (cell, None)
        };
        let border = 2 * reach;
        let nx = if periodic_x {
            (size.x / cell).round() as usize + border
        } else {
            ((size.x / cell).ceil() as usize).max(1) + border
        };
        let nz = ((size.y / cell).ceil() as usize).max(1) + border;
        let nc = nx * nz;
        CellList {
            origin: domain.min - Vector::splat(reach as Real * cell),
            cell,
            nx,
            nz,
            inv_cell: 1.0 / cell,
            reach,
            period_x,
            bound_start: vec![0; nc + 1],
            fluid_start: vec![0; nc + 1],
            cell_of: Vec::new(),
            counts: vec![0; nc + 1],
            cell_buf: Vec::new(),
            bound_sorted: None,
            perm: Vec::new(),
            scratch: PermuteScratch::default(),
        }
    }

    /// The narrowest domain (m) that can be periodic in x for a kernel support `support`: three
    /// supports, so that a particle never meets the same neighbour twice (at any reach).
    pub fn min_periodic_width(support: Real) -> Real {
        3.0 * support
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
                let lo = self.origin.x + self.reach as Real * self.cell;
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
        let r = self.reach as Real;
        // `!(x >= r)` also rejects NaN.
        if !(fx >= r && fz >= r) {
            return None;
        }
        let (ix, iz) = (fx as usize, fz as usize);
        if ix + self.reach >= self.nx || iz + self.reach >= self.nz {
            return None;
        }
        Some((ix, iz))
    }

    /// Sorts the particles by cell (stable counting sort, each block separately) and records the
    /// cell ranges. Fails, changing nothing, if a particle is outside the grid or not finite.
    pub fn rebuild(&mut self, p: &mut Particles) -> Result<(), OutOfDomain> {
        let n = p.len();
        let nb = p.n_bound;
        // The new cells go to cell_buf first, so that the boundary block's can be compared with
        // the cells it was sorted by.
        self.cell_buf.resize(n, 0);
        for i in 0..n {
            match self.cell_coords(p.pos[i]) {
                Some((ix, iz)) => self.cell_buf[i] = (iz * self.nx + ix) as u32,
                None => {
                    return Err(OutOfDomain {
                        index: i,
                        pos: p.pos[i],
                    })
                }
            }
        }
        // Fixed walls never change cells: their block is then still sorted, and its counting
        // sort (two passes over every cell, most of the rebuild at fine resolution) is skipped.
        let bound_unchanged = self.bound_sorted == Some(nb)
            && self.cell_of.len() >= nb
            && self.cell_of[..nb] == self.cell_buf[..nb];
        std::mem::swap(&mut self.cell_of, &mut self.cell_buf);
        self.perm.resize(n, 0);
        let nc = self.n_cells();
        for (range, is_bound) in [(0..nb, true), (nb..n, false)] {
            if is_bound && bound_unchanged {
                for (k, q) in self.perm[..nb].iter_mut().enumerate() {
                    *q = k as u32;
                }
                continue;
            }
            self.counts.fill(0);
            for i in range.clone() {
                self.counts[self.cell_of[i] as usize + 1] += 1;
            }
            let start = if is_bound {
                &mut self.bound_start
            } else {
                &mut self.fluid_start
            };
            // Prefix sums; counts[c] becomes the running insertion offset of cell c (its
            // histogram entry was read one iteration earlier).
            start[0] = range.start as u32;
            for c in 0..nc {
                start[c + 1] = start[c] + self.counts[c + 1];
                self.counts[c] = start[c];
            }
            for i in range {
                let c = self.cell_of[i] as usize;
                self.perm[self.counts[c] as usize] = i as u32;
                self.counts[c] += 1;
            }
        }
        self.bound_sorted = Some(nb);
        p.permute(&self.perm, &mut self.scratch);
        permute_vec(&mut self.cell_of, &self.perm, &mut self.cell_buf);
        Ok(())
    }

    /// The permutation applied by the last [`CellList::rebuild`]: new index i held old `perm()[i]`.
    /// Callers with per-particle arrays of their own reorder them with it.
    pub fn perm(&self) -> &[u32] {
        &self.perm
    }

    /// How many ranges [`CellList::span`] gives for a query in column `ix`: one per row, or two
    /// per row within `reach` columns of a periodic grid's edge.
    #[inline(always)]
    pub fn n_spans(&self, ix: usize) -> usize {
        let width = 2 * self.reach + 1;
        if self.period_x.is_some() && (ix < 2 * self.reach || ix + 2 * self.reach >= self.nx) {
            2 * width
        } else {
            width
        }
    }

    /// Range `k` (below [`CellList::n_spans`]) of the candidate neighbours among `block`
    /// particles (boundary or fluid) in the cells within `reach` of the interior cell `(ix, iz)`,
    /// rows from the lowest up; at a periodic edge two ranges per row, in x order across the wrap
    /// (at the left edge the images of the last columns first, at the right edge those of the
    /// first columns last).
    #[inline(always)]
    pub fn span(&self, ix: usize, iz: usize, fluid: bool, k: usize) -> Span {
        let start = if fluid {
            &self.fluid_start
        } else {
            &self.bound_start
        };
        let (nx, r) = (self.nx, self.reach);
        debug_assert!(ix >= r && iz >= r && ix + r < nx && iz + r < self.nz);
        let width = 2 * r + 1;
        let span = |c0: usize, c1: usize, row: usize, shift: i32| Span {
            start: start[c0] as usize,
            end: start[c1] as usize,
            drow: r as i32 - row as i32,
            shift,
        };
        if self.period_x.is_none() || (ix >= 2 * r && ix + 2 * r < nx) {
            let c = (iz - r + k) * nx + ix - r;
            return span(c, c + width, k, 0);
        }
        // Interior columns r..r + nxi; j, the query's interior column; its neighbourhood
        // j - r..=j + r, wrapped.
        let nxi = nx - 2 * r;
        let (row, first) = (k / 2, k & 1 == 0);
        let base = (iz - r + row) * nx + r;
        let (j, n) = (ix - r, nxi);
        if j < r {
            // Wraps on the left: the last columns' images, then columns 0..=j + r.
            if first {
                span(base + j + n - r, base + n, row, nxi as i32)
            } else {
                span(base, base + j + r + 1, row, 0)
            }
        } else if first {
            // Wraps on the right: columns j - r.., then the first columns' images.
            span(base + j - r, base + n, row, 0)
        } else {
            span(base, base + j + r + 1 - n, row, -(nxi as i32))
        }
    }

    /// The ranges [`CellList::span`] gives for the query at `(ix, iz)`, as a small array.
    #[inline(always)]
    pub fn spans(&self, ix: usize, iz: usize, fluid: bool) -> Spans {
        let mut out = Spans {
            items: [Span::default(); MAX_SPANS],
            len: self.n_spans(ix),
        };
        for k in 0..out.len {
            out.items[k] = self.span(ix, iz, fluid, k);
        }
        out
    }

    /// Calls `f` with each range of [`CellList::span`], in order, for small loop bodies (the
    /// DBC wall continuity, the mDBC ghost sums).
    #[inline(always)]
    pub fn for_each_span<F: FnMut(Span)>(&self, ix: usize, iz: usize, fluid: bool, mut f: F) {
        for k in 0..self.n_spans(ix) {
            f(self.span(ix, iz, fluid, k));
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

    /// Every pair closer than the support is found by the scan, at reach 1 and 2, compared with
    /// brute force.
    #[test]
    fn finds_all_pairs_within_support() {
        for reach in [1, 2] {
            finds_all_pairs(reach);
        }
    }

    fn finds_all_pairs(reach: usize) {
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
        let mut cl = CellList::new(
            Aabb::new(Vector::ZERO, Vector::new(2.0, 1.0)),
            cell,
            reach,
            false,
        );
        assert_eq!(cl.spans(5, 5, true).as_slice().len(), 2 * reach + 1);
        cl.rebuild(&mut p).unwrap();
        assert_eq!(p.n_bound, bound.len());
        assert!(p.kind[..p.n_bound].iter().all(|&k| k == Kind::Wall));
        let check = |cl: &CellList, p: &Particles| {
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
        };
        check(&cl, &p);
        // Fluid moves, walls stay (their block's sort is skipped), then a wall particle moves.
        for i in p.n_bound..p.len() {
            p.pos[i].x = (p.pos[i].x + 0.37) % 2.0;
        }
        cl.rebuild(&mut p).unwrap();
        assert!(cl.perm()[..p.n_bound]
            .iter()
            .enumerate()
            .all(|(k, &q)| q as usize == k));
        check(&cl, &p);
        p.pos[0] = Vector::new(1.95, 0.05);
        cl.rebuild(&mut p).unwrap();
        check(&cl, &p);
        // Outside the grid: an error, not a panic.
        p.pos[3] = Vector::new(5.0, 0.5);
        assert!(cl.rebuild(&mut p).is_err());
        p.pos[3] = Vector::new(Real::NAN, 0.5);
        assert!(cl.rebuild(&mut p).is_err());
    }

    /// Periodic in x: the spans, with their column shifts, find exactly the pairs whose nearest
    /// periodic image is closer than the support, at reach 1 and 2, compared with brute force;
    /// wrap_x lands in range.
    #[test]
    fn periodic_spans_find_nearest_images() {
        for reach in [1, 2] {
            periodic_spans(reach);
        }
    }

    fn periodic_spans(reach: usize) {
        let mut s: u64 = 99;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as Real / (1u64 << 53) as Real
        };
        let fluid: Vec<ParticleInit> = (0..400).map(|_| init(rnd(), rnd(), Kind::Fluid)).collect();
        let mut p = Particles::new(&[], &fluid);
        let support = 0.3;
        let mut cl = CellList::new(Aabb::new(Vector::ZERO, Vector::ONE), support, reach, true);
        assert!((cl.cell - 1.0 / (3 * reach) as Real).abs() < 1e-12);
        cl.rebuild(&mut p).unwrap();
        let l = cl.period_x().unwrap();
        for a in 0..p.len() {
            let (ix, iz) = cl.coords_of(a);
            let mut found = vec![];
            for sp in cl.spans(ix, iz, true).as_slice() {
                for b in sp.start..sp.end {
                    let d = p.pos[a] - p.pos[b] + Vector::new(sp.shift as Real * cl.cell, 0.0);
                    if d.length() < support {
                        assert!((d - cl.min_image(p.pos[a] - p.pos[b])).length() < 1e-12);
                        found.push(b);
                    }
                }
            }
            found.sort();
            let brute: Vec<usize> = (0..p.len())
                .filter(|&b| cl.min_image(p.pos[a] - p.pos[b]).length() < support)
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
