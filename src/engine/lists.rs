//! Neighbour lists for dense periodic boxes (the neighbour-list scheme of Smallenburg 2022,
//! after Donev, Torquato & Stillinger 2005): each particle keeps the particles whose list
//! centres lie within `1 + shell` of its own centre, the position it had when its list was
//! last built. A particle stays within `shell / 2` of its centre (leaving that sphere is its
//! rebuild event), so two particles can touch only while each is on the other's list, and a
//! prediction tests the list instead of 3^D cells. Lists are symmetric: j is on i's list
//! exactly when i is on j's.

use super::cells::CellGrid;
use super::{vec_bytes, Vect};
use serde::{Deserialize, Serialize};

/// The bit of a list's first word that marks an interior centre cell.
const INTERIOR: u32 = 1 << 31;

/// Serialisable for checkpoints: the re-link scratch (`old`, `fresh`) is not kept.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct NeighbourLists<const D: usize> {
    /// Shell width s: lists reach 1 + s, a particle rebuilds on moving s / 2 from its centre.
    pub shell: f64,
    /// Slots per particle: `nbr[i * cap]` holds the length of i's list and, in its top
    /// bit ([`INTERIOR`]), whether its centre's cell is interior; the entries follow.
    cap: usize,
    nbr: Vec<u32>,
    pub centre: Vec<Vect<D>>,
    /// During a re-link: the particle's old neighbours not yet found in reach again, and
    /// the particles newly in reach, whose lists it joins at the end.
    #[serde(skip)]
    old: Vec<u32>,
    #[serde(skip)]
    fresh: Vec<u32>,
}

impl<const D: usize> NeighbourLists<D> {
    /// Empty lists for particles with these centres.
    pub fn new(shell: f64, centre: Vec<Vect<D>>) -> Self {
        let cap = 32;
        NeighbourLists {
            shell,
            cap,
            nbr: vec![0; centre.len() * cap],
            centre,
            old: Vec::new(),
            fresh: Vec::new(),
        }
    }

    /// Squared reach of a list: centres closer than 1 + s are neighbours.
    #[inline(always)]
    pub fn reach2(&self) -> f64 {
        (1.0 + self.shell).powi(2)
    }

    /// Particle `i`'s neighbours.
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        let base = i * self.cap;
        &self.nbr[base + 1..base + 1 + self.len(i)]
    }

    /// Length of `i`'s list (its first word without the interior mark).
    #[inline(always)]
    fn len(&self, i: usize) -> usize {
        (self.nbr[i * self.cap] & !INTERIOR) as usize
    }

    /// Whether `i`'s centre lies in an interior cell, so that every listed centre is at its
    /// plain translate ([`CellGrid::is_interior`]). Kept in the list's first word, which a
    /// prediction reads anyway, instead of read from the cell coordinates: one line less
    /// per particle and event (+3 % at nu = 0.49, 7.17e5 -> 7.40e5 collisions/s).
    #[inline(always)]
    pub fn interior(&self, i: usize) -> bool {
        self.nbr[i * self.cap] & INTERIOR != 0
    }

    /// Whether position `r` lies strictly inside `i`'s shell (the sphere of radius s / 2
    /// about its centre), by a relative margin of 1e-9 in the squared distance, so that a
    /// path grazing the shell counts as leaving it whatever the round-off.
    #[inline(always)]
    pub fn within_shell(&self, i: usize, r: &Vect<D>) -> bool {
        let h = 0.5 * self.shell;
        (r - self.centre[i]).norm_squared() < h * h * (1.0 - 1e-9)
    }

    /// Hint the cache to fetch `i`'s centre and the first line of its list.
    #[inline(always)]
    pub fn prefetch(&self, i: usize) {
        self.prefetch_list(i);
        super::prefetch(self.centre.as_ptr().wrapping_add(i));
    }

    /// Hint the cache to fetch the first line of `i`'s list: its length and 15 entries,
    /// enough for most lists (13-14 entries on average at nu = 0.49 with the shell of 0.6).
    /// Fetching the second line as well measured 2-3 % slower at nu = 0.49, both right after
    /// the FCC start and once it has melted: an event issues about two dozen prefetches, and
    /// the second line is seldom read.
    #[inline(always)]
    fn prefetch_list(&self, i: usize) {
        super::prefetch(self.nbr.as_ptr().wrapping_add(i * self.cap));
    }

    /// Put `j` on `i`'s list, doubling every list's capacity when `i`'s is full (rare: the
    /// lists hold 13-14 entries on average at nu = 0.49 and 20 at most seen, and the layout
    /// is rebuilt the same way every time, so runs stay deterministic).
    pub fn push(&mut self, i: usize, j: usize) {
        if self.len(i) + 1 == self.cap {
            self.grow();
        }
        let base = i * self.cap;
        let len = self.len(i);
        self.nbr[base + 1 + len] = j as u32;
        self.nbr[base] += 1;
    }

    /// Link `i` with every candidate other than itself whose centre lies within reach of
    /// its own (minimum image through `grid` if `wrap`: candidates from the cells about an
    /// interior cell are plain translates). An old neighbour found again (during a re-link)
    /// is already on its list and keeps its place there; `i` joins the lists of the others
    /// in [`NeighbourLists::finish_relink`], which must follow.
    pub fn link(&mut self, i: usize, candidates: &[u32], grid: &CellGrid<D>, wrap: bool) {
        let reach2 = self.reach2();
        let ci = self.centre[i];
        for &j in candidates {
            let j = j as usize;
            let d = self.centre[j] - ci;
            let d = if wrap { grid.min_image(d) } else { d };
            if j != i && d.norm_squared() < reach2 {
                self.push(i, j);
                match self.old.iter().position(|&k| k as usize == j) {
                    Some(k) => {
                        self.old.swap_remove(k);
                    }
                    None => self.fresh.push(j as u32),
                }
            }
        }
    }

    /// Start re-linking `i` about a new centre: its list is emptied (its interior mark
    /// cleared, [`NeighbourLists::set_interior`]) and its old neighbours
    /// set aside, so that [`NeighbourLists::link`] touches only the lists of the particles
    /// that come into reach, and [`NeighbourLists::finish_relink`] only of those that leave.
    /// A particle moves s / 2 between re-links, and most of its neighbours stay: taking it
    /// off every old neighbour's list and putting it back measured 3 % slower at nu = 0.49
    /// (6.76e5 against 6.96e5 collisions/s).
    pub fn begin_relink(&mut self, i: usize) {
        let base = i * self.cap;
        let len = self.len(i);
        self.old.clear();
        self.old
            .extend_from_slice(&self.nbr[base + 1..base + 1 + len]);
        self.nbr[base] = 0;
    }

    /// Mark whether `i`'s centre lies in an interior cell ([`NeighbourLists::interior`]).
    pub fn set_interior(&mut self, i: usize, interior: bool) {
        let base = i * self.cap;
        self.nbr[base] = self.nbr[base] & !INTERIOR | if interior { INTERIOR } else { 0 };
    }

    /// Put `i` on the lists of the particles newly in reach of its centre and take it off
    /// those of its old neighbours out of reach. Their lists are fetched all at once first,
    /// instead of one miss after another.
    pub fn finish_relink(&mut self, i: usize) {
        for &j in self.fresh.iter().chain(&self.old) {
            self.prefetch_list(j as usize);
        }
        for k in 0..self.fresh.len() {
            let j = self.fresh[k] as usize;
            self.push(j, i);
        }
        for k in 0..self.old.len() {
            let j = self.old[k] as usize;
            self.remove(j, i);
        }
        self.fresh.clear();
        self.old.clear();
    }

    /// Take `j` off `i`'s list (the last entry takes its place).
    pub fn remove(&mut self, i: usize, j: usize) {
        let base = i * self.cap;
        let len = self.len(i);
        let list = &mut self.nbr[base + 1..base + 1 + len];
        if let Some(k) = list.iter().position(|&x| x as usize == j) {
            list[k] = list[len - 1];
            self.nbr[base] -= 1;
        }
    }

    fn grow(&mut self) {
        let cap = 2 * self.cap;
        let mut nbr = vec![0; self.centre.len() * cap];
        for (old, new) in self.nbr.chunks(self.cap).zip(nbr.chunks_mut(cap)) {
            new[..self.cap].copy_from_slice(old);
        }
        self.nbr = nbr;
        self.cap = cap;
    }

    /// Re-store the lists in a new particle order: particle `order[k]` becomes `k`, and
    /// `inverse` maps old indices to new.
    pub fn permute(&mut self, order: &[u32], inverse: &[u32]) {
        let mut nbr = vec![0; self.nbr.len()];
        for (new, &old) in order.iter().enumerate() {
            let list = self.of(old as usize);
            let base = new * self.cap;
            nbr[base] = self.nbr[old as usize * self.cap];
            for (slot, &j) in nbr[base + 1..].iter_mut().zip(list) {
                *slot = inverse[j as usize];
            }
        }
        self.nbr = nbr;
        self.centre = order.iter().map(|&o| self.centre[o as usize]).collect();
    }

    /// The same lists with allocations no larger than their contents (as every build and
    /// permutation leaves them), for lists read back from a checkpoint.
    pub fn compacted(mut self) -> Self {
        self.nbr.shrink_to_fit();
        self.centre.shrink_to_fit();
        self
    }

    /// Heap memory of the lists and centres, in bytes.
    pub fn heap_bytes(&self) -> usize {
        vec_bytes(&self.nbr) + vec_bytes(&self.centre)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Push, remove and growth keep every entry and the interior mark; a permutation renames
    /// them and carries the mark along.
    #[test]
    fn push_remove_grow_permute() {
        let mut l = NeighbourLists::<2>::new(0.2, vec![Vect::<2>::zeros(); 3]);
        l.set_interior(0, true);
        for j in 0..40 {
            l.push(0, j % 3);
        }
        assert_eq!(l.of(0).len(), 40);
        l.remove(0, 2);
        assert_eq!(l.of(0).len(), 39);
        l.push(1, 2);
        l.push(1, 0);
        l.permute(&[2, 0, 1], &[1, 2, 0]);
        assert_eq!(l.of(2), &[0, 1]);
        assert_eq!(l.of(1).len(), 39);
        assert!(l.interior(1) && !l.interior(0) && !l.interior(2));
        l.set_interior(1, false);
        assert!(!l.interior(1));
        assert_eq!(l.of(1).len(), 39, "the mark is not part of the length");
    }

    /// A re-link about a moved centre leaves every list holding exactly the particles in
    /// reach of the new centres, as a build from scratch does, across the periodic wrap.
    #[test]
    fn relink_matches_a_fresh_build() {
        use crate::engine::random::{open_unit, rng_from_seed};
        let side = 8.0;
        let n = 300;
        let grid = CellGrid::<3>::new(
            Vect::<3>::zeros(),
            Vect::<3>::repeat(side),
            [true; 3],
            1.5,
            1.5,
            n,
        );
        let mut rng = rng_from_seed(7);
        let mut centre: Vec<Vect<3>> = (0..n)
            .map(|_| Vect::<3>::from_fn(|_, _| side * open_unit(&mut rng)))
            .collect();
        let all: Vec<u32> = (0..n as u32).collect();
        let build = |centre: &[Vect<3>]| {
            let mut l = NeighbourLists::new(0.5, centre.to_vec());
            for i in 0..n {
                l.link(i, &all[i + 1..], &grid, true);
                l.finish_relink(i);
            }
            l
        };
        let sorted = |l: &NeighbourLists<3>, i: usize| {
            let mut v = l.of(i).to_vec();
            v.sort_unstable();
            v
        };
        let mut lists = build(&centre);
        for step in 0..200 {
            let i = step * 7 % n;
            let d = Vect::<3>::from_fn(|_, _| 0.5 * open_unit(&mut rng) - 0.25);
            centre[i] = (centre[i] + d).map(|x| x.rem_euclid(side));
            lists.begin_relink(i);
            lists.centre[i] = centre[i];
            lists.link(i, &all, &grid, true);
            lists.finish_relink(i);
        }
        let fresh = build(&centre);
        for i in 0..n {
            assert_eq!(sorted(&lists, i), sorted(&fresh, i), "list of {i}");
        }
    }
}
