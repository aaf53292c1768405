//! Particle records in 64-byte-aligned blocks of four. A vector of records is aligned to 16
//! bytes only, so a 64-byte 3D record straddled two cache lines and every candidate test
//! touched both. In blocks each 3D record fills exactly one line (+5-6 % collisions/s in the
//! 3D benchmark systems), and 2D records (48 bytes) keep their size: four fill three lines
//! (padding them to 64 bytes measured 6 % slower in the 2D boxes and channel).

use super::sim::Particle;
use super::vec_bytes;

const PER_BLOCK: usize = 4;

#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
struct Block<const D: usize>([Particle<D>; PER_BLOCK]);

/// The particle records of a system, indexed 0..len.
#[derive(Clone, Debug)]
pub struct Records<const D: usize> {
    blocks: Vec<Block<D>>,
    n: usize,
}

impl<const D: usize> Records<D> {
    /// Records holding `p` in order (the slots past the last record of the last block hold
    /// copies of it and are never read).
    pub fn new(p: Vec<Particle<D>>) -> Self {
        let n = p.len();
        let blocks = p
            .chunks(PER_BLOCK)
            .map(|chunk| Block(std::array::from_fn(|k| chunk[k.min(chunk.len() - 1)])))
            .collect();
        Records { blocks, n }
    }

    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Address of record `i`, for a prefetch (any `i`: the address is never dereferenced).
    #[inline(always)]
    pub fn ptr(&self, i: usize) -> *const Particle<D> {
        (self.blocks.as_ptr() as *const Particle<D>).wrapping_add(i)
    }

    /// Hint the cache to fetch record `i` (any `i`): both lines of a 2D record that
    /// straddles two (every second one: four 48-byte records fill three lines).
    #[inline(always)]
    pub fn prefetch(&self, i: usize) {
        let first = self.ptr(i);
        super::prefetch(first);
        if 64 % std::mem::size_of::<Particle<D>>() != 0 {
            super::prefetch(
                (first as *const u8).wrapping_add(std::mem::size_of::<Particle<D>>() - 1),
            );
        }
    }

    pub fn iter(&self) -> impl DoubleEndedIterator<Item = &Particle<D>> + ExactSizeIterator + '_ {
        (0..self.n).map(move |i| &self[i])
    }

    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut Particle<D>> + '_ {
        self.blocks
            .iter_mut()
            .flat_map(|b| b.0.iter_mut())
            .take(self.n)
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        vec_bytes(&self.blocks)
    }
}

impl<const D: usize> FromIterator<Particle<D>> for Records<D> {
    fn from_iter<I: IntoIterator<Item = Particle<D>>>(iter: I) -> Self {
        Records::new(iter.into_iter().collect())
    }
}

impl<const D: usize> std::ops::Index<usize> for Records<D> {
    type Output = Particle<D>;

    #[inline(always)]
    fn index(&self, i: usize) -> &Particle<D> {
        debug_assert!(i < self.n);
        &self.blocks[i / PER_BLOCK].0[i % PER_BLOCK]
    }
}

impl<const D: usize> std::ops::IndexMut<usize> for Records<D> {
    #[inline(always)]
    fn index_mut(&mut self, i: usize) -> &mut Particle<D> {
        debug_assert!(i < self.n);
        &mut self.blocks[i / PER_BLOCK].0[i % PER_BLOCK]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::Vect;

    /// Every record keeps its index through blocks with a partial last block, and 3D
    /// records start on cache lines.
    #[test]
    fn records_keep_order_and_alignment() {
        for n in [1usize, 3, 4, 5, 9] {
            let p: Vec<Particle<3>> = (0..n)
                .map(|k| Particle::at_rest(Vect::<3>::repeat(k as f64)))
                .collect();
            let mut rec = Records::new(p);
            assert_eq!(rec.len(), n);
            assert_eq!(rec.iter().count(), n);
            for k in 0..n {
                assert_eq!(rec[k].r[0], k as f64);
                assert_eq!(rec.ptr(k) as usize % 64, 0);
            }
            rec[n - 1].t = 2.0;
            assert_eq!(rec.iter().last().map(|p| p.t), Some(2.0));
            assert_eq!(rec.iter_mut().count(), n);
        }
    }
}
