//! The cell grid: a box [lo, lo + len) split into cells no narrower than one diameter, each
//! with a doubly linked list of the particles whose centres lie inside. Lists end in a
//! sentinel particle whose successor is itself, and neighbour entries beyond the end of a
//! non-periodic grid name a sentinel cell that is always empty, so a walk can follow links
//! without testing for their end first. Neighbour cells and the slabs of new neighbours entered
//! at a crossing are precomputed per cell, so the hot path only walks index arrays. Periodic
//! axes wrap; the others end at the walls, except in the quadrant domain, where the faces
//! x = 0 and y = 0 are rotating seams: the cells beyond a seam are the real cells along the
//! other seam seen through a 90-degree rotation about the z axis (Hirshfeld & Rapaport
//! 1998), and a neighbour-table entry carries that rotation in its top two bits.

use super::{vec_bytes, Vect};

const NONE: u32 = u32::MAX;

/// Fewest cells along a periodic axis. Pair events are predicted with the minimum image of
/// the separation, which is the image through which two particles in neighbouring cells
/// (less than two cell widths apart) can meet only if two widths are less than half the
/// period. With three cells an approaching pair met through the other image unseen; with
/// four, two particles on opposite faces sit exactly half a period apart, a tie.
pub const MIN_PERIODIC_CELLS: usize = 5;

/// Top two bits of a neighbour-table entry: the rotation about the z axis under which the
/// cell's particles are seen (quadrant seams), see [`Rotation`].
const ROT_SHIFT: u32 = 30;
const CELL_MASK: u32 = (1 << ROT_SHIFT) - 1;

/// A rotation about the z axis by a multiple of 90 degrees, acting on axes 0 and 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rotation {
    Identity = 0,
    /// +90 degrees: (x, y) -> (-y, x).
    Plus = 1,
    /// -90 degrees: (x, y) -> (y, -x).
    Minus = 2,
    /// 180 degrees: (x, y) -> (-x, -y).
    Half = 3,
}

impl Rotation {
    pub const ALL: [Rotation; 4] = [
        Rotation::Identity,
        Rotation::Plus,
        Rotation::Minus,
        Rotation::Half,
    ];

    /// The rotation in the top two bits of a neighbour entry or a tagged candidate.
    #[inline(always)]
    pub fn of_tagged(tagged: u32) -> Rotation {
        Rotation::ALL[(tagged >> ROT_SHIFT) as usize]
    }

    /// The rotation that undoes this one.
    #[inline(always)]
    pub fn inverse(self) -> Rotation {
        match self {
            Rotation::Plus => Rotation::Minus,
            Rotation::Minus => Rotation::Plus,
            r => r,
        }
    }

    /// Rotate a position or velocity.
    #[inline(always)]
    pub fn apply<const D: usize>(self, mut v: Vect<D>) -> Vect<D> {
        let (x, y) = (v[0], v[1]);
        match self {
            Rotation::Identity => {}
            Rotation::Plus => {
                v[0] = -y;
                v[1] = x;
            }
            Rotation::Minus => {
                v[0] = y;
                v[1] = -x;
            }
            Rotation::Half => {
                v[0] = -x;
                v[1] = -y;
            }
        }
        v
    }
}

#[derive(Clone, Debug)]
pub struct CellGrid<const D: usize> {
    pub lo: Vect<D>,
    pub len: Vect<D>,
    pub width: Vect<D>,
    pub dims: [usize; D],
    pub periodic: [bool; D],
    stride: [usize; D],
    /// First particle of each cell, `end` for an empty one; one more, always empty, entry
    /// at index `cell_count()` (the sentinel cell).
    head: Vec<u32>,
    /// Successor and predecessor of each particle in its cell's list, `end` at the ends;
    /// one more entry, at index `end`, with `next[end] == end`.
    next: Vec<u32>,
    prev: Vec<u32>,
    /// The sentinel particle index (the particle count).
    end: u32,
    /// Cell coordinates of each particle.
    pub coord: Vec<[i32; D]>,
    /// Index offsets of the 3^D neighbours of an interior cell (itself included), and of the
    /// 3^(D-1) cells that become neighbours on entering it along (axis, direction).
    offsets: Vec<i64>,
    slab_offsets: Vec<i64>,
    /// Boundary cells only (a face on a wrap, a wall or a seam): the row of each cell in the
    /// tables below, NONE for interior cells. Interior neighbours are computed from the
    /// offsets, so the tables stay small enough to stay in cache.
    row: Vec<u32>,
    /// Per boundary cell, its 3^D neighbour entries, the sentinel cell where the grid ends.
    neighbours: Vec<u32>,
    /// Per boundary cell and (axis, direction), the 3^(D-1) entries that become neighbours
    /// when a particle enters the cell moving along `axis` in `direction`.
    slabs: Vec<u32>,
    n_neigh: usize,
    n_slab: usize,
    /// Quadrant domain: the lower faces of axes 0 and 1 are rotating seams.
    pub quadrant: bool,
}

impl<const D: usize> CellGrid<D> {
    /// Grid over [lo, lo + len) with cells of width at least `min_width` (one diameter) and
    /// about `target` wide. A periodic axis gets at least [`MIN_PERIODIC_CELLS`] cells.
    pub fn new(
        lo: Vect<D>,
        len: Vect<D>,
        periodic: [bool; D],
        target: f64,
        min_width: f64,
        n: usize,
    ) -> Self {
        Self::with_widths(lo, len, periodic, Vect::<D>::repeat(target), min_width, n)
    }

    /// Cell counts and widths along each axis for target widths `target`: as many cells as
    /// fit at least `min_width` and about `target` wide, [`MIN_PERIODIC_CELLS`] at least on a
    /// periodic axis.
    fn layout(
        len: Vect<D>,
        periodic: [bool; D],
        target: Vect<D>,
        min_width: f64,
    ) -> ([usize; D], Vect<D>) {
        let mut dims = [1usize; D];
        let mut width = len;
        for a in 0..D {
            let w = target[a].max(min_width);
            let mut k = ((len[a] / w).floor() as usize).max(1);
            if periodic[a] {
                k = k.max(MIN_PERIODIC_CELLS);
            }
            dims[a] = k;
            width[a] = len[a] / k as f64;
            assert!(
                !periodic[a] || width[a] >= min_width,
                "periodic axis {a} of length {} is shorter than {MIN_PERIODIC_CELLS} cells of width {min_width}",
                len[a]
            );
        }
        (dims, width)
    }

    /// As [`CellGrid::new`] with a target width per axis (anisotropic cells).
    pub fn with_widths(
        lo: Vect<D>,
        len: Vect<D>,
        periodic: [bool; D],
        target: Vect<D>,
        min_width: f64,
        n: usize,
    ) -> Self {
        let (dims, width) = Self::layout(len, periodic, target, min_width);
        let mut stride = [1usize; D];
        for a in 1..D {
            stride[a] = stride[a - 1] * dims[a - 1];
        }
        let cells: usize = dims.iter().product();
        let n_neigh = 3usize.pow(D as u32);
        let n_slab = 3usize.pow(D as u32 - 1);
        let mut grid = CellGrid {
            lo,
            len,
            width,
            dims,
            periodic,
            stride,
            head: vec![n as u32; cells + 1],
            next: vec![n as u32; n + 1],
            prev: vec![n as u32; n + 1],
            end: n as u32,
            coord: vec![[0; D]; n],
            offsets: Vec::new(),
            slab_offsets: Vec::new(),
            row: vec![NONE; cells],
            neighbours: Vec::new(),
            slabs: Vec::new(),
            n_neigh,
            n_slab,
            quadrant: false,
        };
        grid.build_tables();
        grid
    }

    /// The same grid as the quadrant x >= 0, y >= 0 of a domain symmetric under 90-degree
    /// rotations about the z axis: the faces x = 0 and y = 0 become rotating seams. The grid
    /// must start at x = y = 0 and be square in (x, y); cells are made square in (x, y) (the
    /// larger of the two widths) so that the rotation maps cells onto cells.
    pub fn into_quadrant(mut self) -> Self {
        assert!(D >= 2, "the quadrant needs two rotating axes");
        assert!(
            self.lo[0] == 0.0 && self.lo[1] == 0.0 && self.len[0] == self.len[1],
            "the quadrant grid starts at the z axis and is square in (x, y)"
        );
        assert!(
            !self.periodic[0] && !self.periodic[1],
            "the seams replace periodicity"
        );
        let k = self.dims[0].min(self.dims[1]);
        self.dims[0] = k;
        self.dims[1] = k;
        self.width[0] = self.len[0] / k as f64;
        self.width[1] = self.width[0];
        self.stride = [1usize; D];
        for a in 1..D {
            self.stride[a] = self.stride[a - 1] * self.dims[a - 1];
        }
        let cells: usize = self.dims.iter().product();
        assert!(
            cells <= CELL_MASK as usize,
            "too many cells for tagged entries"
        );
        self.head = vec![self.end; cells + 1];
        self.row = vec![NONE; cells];
        self.quadrant = true;
        self.build_tables();
        self
    }

    /// The cell widths [`CellGrid::reshaped`] would give for `target`, without building it
    /// (in the quadrant, square in (x, y) as [`CellGrid::into_quadrant`] makes them).
    pub fn reshaped_widths(&self, target: Vect<D>) -> Vect<D> {
        let (dims, mut width) = Self::layout(self.len, self.periodic, target, 1.0);
        if self.quadrant {
            width[0] = self.len[0] / dims[0].min(dims[1]) as f64;
            width[1] = width[0];
        }
        width
    }

    /// A grid over the same region and topology (periodic axes, quadrant seams) with cells
    /// about `target` wide per axis, for `n` particles.
    pub fn reshaped(&self, target: Vect<D>, n: usize) -> Self {
        let grid = Self::with_widths(self.lo, self.len, self.periodic, target, 1.0, n);
        if self.quadrant {
            grid.into_quadrant()
        } else {
            grid
        }
    }

    /// Heap memory of the lists and tables, in bytes.
    pub fn heap_bytes(&self) -> usize {
        vec_bytes(&self.head)
            + vec_bytes(&self.next)
            + vec_bytes(&self.prev)
            + vec_bytes(&self.coord)
            + vec_bytes(&self.offsets)
            + vec_bytes(&self.slab_offsets)
            + vec_bytes(&self.row)
            + vec_bytes(&self.neighbours)
            + vec_bytes(&self.slabs)
    }

    pub fn cell_count(&self) -> usize {
        self.head.len() - 1
    }

    fn wrap(&self, a: usize, c: i32) -> Option<i32> {
        let k = self.dims[a] as i32;
        if (0..k).contains(&c) {
            Some(c)
        } else if self.periodic[a] {
            Some(c.rem_euclid(k))
        } else {
            None
        }
    }

    fn index_of(&self, c: &[i32; D]) -> usize {
        (0..D).map(|a| c[a] as usize * self.stride[a]).sum()
    }

    fn coords_of(&self, idx: usize) -> [i32; D] {
        std::array::from_fn(|a| ((idx / self.stride[a]) % self.dims[a]) as i32)
    }

    /// The cell at `base + offset`, wrapped, or the sentinel cell outside a non-periodic
    /// grid. In the quadrant, a cell beyond a seam is the real cell it is the rotated image
    /// of, tagged with the rotation that carries that cell's particles there.
    fn offset_cell(&self, base: &[i32; D], off: &[i32; D]) -> u32 {
        let mut c: [i32; D] = std::array::from_fn(|a| base[a] + off[a]);
        let mut rot = Rotation::Identity;
        if self.quadrant {
            // Beyond x = 0 (column -1, row y): real cell (row y, column 0) turned by +90
            // degrees; beyond y = 0: real cell (column 0, row x) turned by -90; beyond both:
            // cell (0, 0) turned by 180.
            let (x, y) = (c[0], c[1]);
            (c[0], c[1], rot) = match (x < 0, y < 0) {
                (false, false) => (x, y, Rotation::Identity),
                (true, false) => (y, -1 - x, Rotation::Plus),
                (false, true) => (-1 - y, x, Rotation::Minus),
                (true, true) => (-1 - x, -1 - y, Rotation::Half),
            };
        }
        for (a, ca) in c.iter_mut().enumerate() {
            match self.wrap(a, *ca) {
                Some(w) => *ca = w,
                None => return self.cell_count() as u32,
            }
        }
        self.index_of(&c) as u32 | (rot as u32) << ROT_SHIFT
    }

    fn build_tables(&mut self) {
        let cells = self.cell_count();
        let offsets: Vec<[i32; D]> = (0..self.n_neigh)
            .map(|mut k| {
                let mut o = [0i32; D];
                for oa in o.iter_mut() {
                    *oa = (k % 3) as i32 - 1;
                    k /= 3;
                }
                o
            })
            .collect();
        let linear =
            |o: &[i32; D]| -> i64 { (0..D).map(|a| o[a] as i64 * self.stride[a] as i64).sum() };
        self.offsets = offsets.iter().map(linear).collect();
        self.slab_offsets.clear();
        for a in 0..D {
            for s in [-1i32, 1] {
                let slab = offsets.iter().filter(|o| o[a] == s).map(linear);
                self.slab_offsets.extend(slab);
            }
        }
        self.neighbours.clear();
        self.slabs.clear();
        let mut rows = 0u32;
        for cell in 0..cells {
            let base = self.coords_of(cell);
            if self.is_interior(&base) {
                self.row[cell] = NONE;
                continue;
            }
            self.row[cell] = rows;
            rows += 1;
            for off in &offsets {
                self.neighbours.push(self.offset_cell(&base, off));
            }
            for a in 0..D {
                for s in [-1i32, 1] {
                    for off in offsets.iter().filter(|o| o[a] == s) {
                        self.slabs.push(self.offset_cell(&base, off));
                    }
                }
            }
        }
        self.neighbours.shrink_to_fit();
        self.slabs.shrink_to_fit();
    }

    /// Whether every neighbour of the cell at `c` is the plain translate (no wrap, wall or
    /// seam in reach).
    #[inline(always)]
    pub fn is_interior(&self, c: &[i32; D]) -> bool {
        (0..D).all(|a| c[a] >= 1 && c[a] + 2 <= self.dims[a] as i32)
    }

    /// Cell coordinates of a position, clamped into the grid.
    pub fn locate(&self, r: &Vect<D>) -> [i32; D] {
        let mut c = [0i32; D];
        for a in 0..D {
            let k = ((r[a] - self.lo[a]) / self.width[a]).floor() as i64;
            c[a] = k.clamp(0, self.dims[a] as i64 - 1) as i32;
        }
        c
    }

    /// Empty every cell.
    pub fn clear(&mut self) {
        let end = self.end;
        self.head.iter_mut().for_each(|h| *h = end);
    }

    pub fn insert(&mut self, i: usize, c: [i32; D]) {
        let cell = self.index_of(&c);
        self.coord[i] = c;
        let h = self.head[cell];
        self.next[i] = h;
        self.prev[i] = self.end;
        if h != self.end {
            self.prev[h as usize] = i as u32;
        }
        self.head[cell] = i as u32;
    }

    /// Move particle `i` to the cell at `c`.
    pub fn relocate(&mut self, i: usize, c: [i32; D]) {
        self.remove(i);
        self.insert(i, c);
    }

    fn remove(&mut self, i: usize) {
        let cell = self.index_of(&self.coord[i]);
        let (p, n) = (self.prev[i], self.next[i]);
        if p != self.end {
            self.next[p as usize] = n;
        } else {
            self.head[cell] = n;
        }
        if n != self.end {
            self.prev[n as usize] = p;
        }
    }

    /// Lower and upper face of particle `i`'s cell along `axis`.
    #[inline(always)]
    pub fn faces(&self, i: usize, axis: usize) -> (f64, f64) {
        let lo = self.lo[axis] + self.coord[i][axis] as f64 * self.width[axis];
        (lo, lo + self.width[axis])
    }

    /// Whether leaving the cell through this face leaves a non-periodic grid (never happens:
    /// a wall comes first). The quadrant's seams are not outer faces.
    #[inline(always)]
    pub fn is_outer_face(&self, i: usize, axis: usize, up: bool) -> bool {
        let c = self.coord[i][axis];
        !self.periodic[axis]
            && if up {
                c + 1 >= self.dims[axis] as i32
            } else {
                c == 0 && !(self.quadrant && axis < 2)
            }
    }

    /// Whether leaving the cell through this face crosses a quadrant seam.
    #[inline(always)]
    pub fn is_seam(&self, i: usize, axis: usize, up: bool) -> bool {
        self.quadrant && axis < 2 && !up && self.coord[i][axis] == 0
    }

    /// Carry particle `i` across the seam it is leaving through (axis 0: x = 0, axis 1:
    /// y = 0) into the rotated image of its cell along the other seam; returns the rotation
    /// to apply to its position and velocity.
    pub fn cross_seam(&mut self, i: usize, axis: usize) -> Rotation {
        self.remove(i);
        let mut c = self.coord[i];
        let rot = if axis == 0 {
            // (0, y) -> (y, 0): turned by -90 degrees.
            c[0] = c[1];
            c[1] = 0;
            Rotation::Minus
        } else {
            // (x, 0) -> (0, x): turned by +90 degrees.
            c[1] = c[0];
            c[0] = 0;
            Rotation::Plus
        };
        self.insert(i, c);
        rot
    }

    /// Move particle `i` one cell along `axis`; returns the periodic shift to apply to its
    /// position (+-len or 0) when it wraps.
    pub fn step(&mut self, i: usize, axis: usize, up: bool) -> f64 {
        self.remove(i);
        let mut c = self.coord[i];
        c[axis] += if up { 1 } else { -1 };
        let k = self.dims[axis] as i32;
        let mut shift = 0.0;
        if c[axis] >= k {
            c[axis] -= k;
            shift = -self.len[axis];
        } else if c[axis] < 0 {
            c[axis] += k;
            shift = self.len[axis];
        }
        self.insert(i, c);
        shift
    }

    /// The 3^D neighbour entries of the cell at coordinates `c` (itself included).
    #[inline(always)]
    pub fn neighbours(&self, c: &[i32; D]) -> Entries<'_> {
        let cell = self.index_of(c);
        if self.is_interior(c) {
            Entries::Offsets {
                base: cell as i64,
                offsets: self.offsets.iter(),
            }
        } else {
            let row = self.row[cell] as usize * self.n_neigh;
            Entries::Table(self.neighbours[row..row + self.n_neigh].iter())
        }
    }

    /// The entries that became neighbours after entering the cell at `c` along `axis`,
    /// direction `up`.
    #[inline(always)]
    pub fn slab(&self, c: &[i32; D], axis: usize, up: bool) -> Entries<'_> {
        let cell = self.index_of(c);
        let k = (2 * axis + up as usize) * self.n_slab;
        if self.is_interior(c) {
            Entries::Offsets {
                base: cell as i64,
                offsets: self.slab_offsets[k..k + self.n_slab].iter(),
            }
        } else {
            let row = self.row[cell] as usize * 2 * D * self.n_slab + k;
            Entries::Table(self.slabs[row..row + self.n_slab].iter())
        }
    }

    /// The particles of `entries`, see [`Particles`].
    #[inline(always)]
    pub fn particles<'a>(&'a self, entries: Entries<'a>) -> Particles<'a, D> {
        Particles {
            grid: self,
            entries,
            tag: 0,
            j: self.end,
        }
    }

    /// Call `test` on the particles of `entries` other than `skip`, tagged as
    /// [`CellGrid::particles`] yields them and in the same order, gathered in chunks of at
    /// most `N` (N >= 4), after `touch` has seen each (the sentinel included: touch may
    /// only hint, never read). The first two particles of each cell are taken without a branch
    /// (a cell holds 0, 1 or 2 at the occupancies the scenes choose, and which is close to
    /// random), longer lists by a loop.
    #[inline(always)]
    pub fn for_each_chunk<const N: usize>(
        &self,
        entries: Entries<'_>,
        skip: u32,
        touch: impl Fn(u32),
        mut test: impl FnMut(&[u32]),
    ) {
        let end = self.end;
        let mut buf = [0u32; N];
        let mut k = 0;
        for entry in entries {
            if k + 2 > N {
                test(&buf[..k]);
                k = 0;
            }
            let tag = entry & !CELL_MASK;
            let first = self.first(entry);
            touch(first);
            buf[k] = first | tag;
            k += (first != end && first != skip) as usize;
            let second = self.next[first as usize];
            touch(second);
            buf[k] = second | tag;
            k += (second != end && second != skip) as usize;
            let mut j = self.next[second as usize];
            while j != end {
                if k == N {
                    test(&buf[..k]);
                    k = 0;
                }
                touch(j);
                buf[k] = j | tag;
                k += (j != skip) as usize;
                j = self.next[j as usize];
            }
        }
        test(&buf[..k]);
    }

    /// Call `touch` on the first particle of every entry (the sentinel for an empty cell:
    /// touch may only hint, never read).
    #[inline(always)]
    pub fn touch_firsts(&self, entries: Entries<'_>, touch: impl Fn(u32)) {
        for entry in entries {
            touch(self.first(entry));
        }
    }

    /// Hint the cache to fetch the link of the first particle of every entry, so that the
    /// walks of [`CellGrid::for_each_chunk`] along the cells' lists start from the cache.
    #[inline(always)]
    pub fn prefetch_links(&self, entries: Entries<'_>) {
        for entry in entries {
            super::prefetch(self.next.as_ptr().wrapping_add(self.first(entry) as usize));
        }
    }

    /// Hint the cache to fetch the list head of every entry.
    #[inline(always)]
    pub fn prefetch_heads(&self, entries: Entries<'_>) {
        for entry in entries {
            super::prefetch(
                self.head
                    .as_ptr()
                    .wrapping_add((entry & CELL_MASK) as usize),
            );
        }
    }

    /// Bring a position back into [lo, lo + len) along the periodic axes (from less than
    /// one period outside).
    pub fn wrap_position(&self, r: &mut Vect<D>) {
        for a in 0..D {
            if self.periodic[a] {
                if r[a] < self.lo[a] {
                    r[a] += self.len[a];
                } else if r[a] >= self.lo[a] + self.len[a] {
                    r[a] -= self.len[a];
                }
            }
        }
    }

    /// The first particle of a neighbour-table entry (`end` for an empty cell).
    #[inline(always)]
    fn first(&self, entry: u32) -> u32 {
        self.head[(entry & CELL_MASK) as usize]
    }

    /// Minimum image of a separation along the periodic axes.
    #[inline(always)]
    pub fn min_image(&self, mut d: Vect<D>) -> Vect<D> {
        for a in 0..D {
            if self.periodic[a] {
                let l = self.len[a];
                if d[a] > 0.5 * l {
                    d[a] -= l;
                } else if d[a] < -0.5 * l {
                    d[a] += l;
                }
            }
        }
        d
    }
}

/// Neighbour entries of one cell: translates of an interior cell (`Offsets`, never across a
/// wrap, wall or seam, so their separations need no minimum image), or a boundary cell's row.
#[derive(Clone)]
pub enum Entries<'a> {
    Offsets {
        base: i64,
        offsets: std::slice::Iter<'a, i64>,
    },
    Table(std::slice::Iter<'a, u32>),
}

impl Iterator for Entries<'_> {
    type Item = u32;

    #[inline(always)]
    fn next(&mut self) -> Option<u32> {
        match self {
            Entries::Offsets { base, offsets } => offsets.next().map(|&o| (*base + o) as u32),
            Entries::Table(t) => t.next().copied(),
        }
    }
}

/// A candidate from [`CellGrid::particles`] is the particle index in these low bits, with
/// the rotation of its entry in the top two ([`Rotation::of_tagged`]).
pub const INDEX_MASK: u32 = CELL_MASK;

/// The particles of a sequence of neighbour entries, each tagged with its entry's rotation.
pub struct Particles<'a, const D: usize> {
    grid: &'a CellGrid<D>,
    entries: Entries<'a>,
    tag: u32,
    j: u32,
}

impl<const D: usize> Iterator for Particles<'_, D> {
    type Item = u32;

    #[inline(always)]
    fn next(&mut self) -> Option<u32> {
        while self.j == self.grid.end {
            let entry = self.entries.next()?;
            self.tag = entry & !CELL_MASK;
            self.j = self.grid.first(entry);
        }
        let j = self.j;
        self.j = self.grid.next[j as usize];
        Some(j | self.tag)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::vector;

    /// A periodic 5 x 5 grid: every cell has 9 distinct neighbours, and the slab entered by a
    /// step up in x holds the 3 cells one column further.
    #[test]
    fn periodic_tables() {
        let g = CellGrid::<2>::new(
            vector![0.0, 0.0],
            vector![5.0, 5.0],
            [true, true],
            1.0,
            1.0,
            0,
        );
        for cell in 0..25 {
            let mut n: Vec<u32> = g.neighbours(&g.coords_of(cell)).collect();
            n.sort();
            n.dedup();
            assert_eq!(n.len(), 9);
        }
        for c in g.slab(&g.coords_of(0), 0, true) {
            assert_eq!(g.coords_of(c as usize)[0], 1);
        }
    }

    /// The chunked gather yields what the list walk yields, minus the skipped particle, in
    /// the same order: cells with 0 to 6 particles (past the two taken without a branch),
    /// chunks of 4 (so cells straddle chunks), entries beyond a wall (the sentinel cell).
    #[test]
    fn chunks_match_the_list_walk() {
        let n = 40;
        let mut g = CellGrid::<2>::new(
            vector![0.0, 0.0],
            vector![4.0, 5.0],
            [false, true],
            1.0,
            1.0,
            n,
        );
        for i in 0..n {
            g.insert(i, [(i % 7 % 4) as i32, (i % 3) as i32]);
        }
        for cell in 0..g.cell_count() {
            let c = g.coords_of(cell);
            for skip in [0, 5, 17, n as u32] {
                let walk: Vec<u32> = g
                    .particles(g.neighbours(&c))
                    .filter(|&j| j & INDEX_MASK != skip)
                    .collect();
                let mut chunks = Vec::new();
                let touched = std::cell::Cell::new(0);
                g.for_each_chunk::<4>(
                    g.neighbours(&c),
                    skip,
                    |_| touched.set(touched.get() + 1),
                    |k| {
                        assert!(k.len() <= 4);
                        chunks.extend_from_slice(k)
                    },
                );
                assert_eq!(chunks, walk, "cell {c:?} skip {skip}");
                assert!(touched.get() >= walk.len());
            }
        }
    }

    /// A period of 50 with a requested width of 13 would give three cells; it gets five, the
    /// fewest for which the minimum image is the image the neighbour cells pair up.
    #[test]
    fn short_periodic_axes_get_five_cells() {
        let g = CellGrid::<2>::new(
            vector![0.0, 0.0],
            vector![50.0, 99.0],
            [true, false],
            13.0,
            1.0,
            0,
        );
        assert_eq!(g.dims, [5, 7]);
    }

    /// The widths predicted without building a grid are those of the grid built, with and
    /// without quadrant seams, for anisotropic targets.
    #[test]
    fn reshaped_widths_match_the_built_grid() {
        let len = vector![30.0, 30.0, 12.0];
        let plain = CellGrid::<3>::new(Vect::<3>::zeros(), len, [false, false, true], 2.0, 1.0, 0);
        for grid in [plain.clone(), plain.into_quadrant()] {
            for target in [vector![1.5, 3.7, 2.2], vector![6.0, 1.1, 2.5]] {
                assert_eq!(grid.reshaped_widths(target), grid.reshaped(target, 0).width);
            }
        }
    }

    /// Stepping off the end of a periodic axis wraps the cell and reports the position shift.
    #[test]
    fn wrap_shift() {
        let mut g = CellGrid::<2>::new(
            vector![0.0, 0.0],
            vector![5.0, 4.0],
            [true, false],
            1.0,
            1.0,
            1,
        );
        g.insert(0, [4, 0]);
        assert_eq!(g.step(0, 0, true), -5.0);
        assert_eq!(g.coord[0], [0, 0]);
        assert!(g.is_outer_face(0, 1, false));
    }
}
