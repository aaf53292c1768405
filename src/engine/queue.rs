//! Event scheduler: a complete 4-ary tournament tree over the particles, one leaf each,
//! holding the time of the particle's single pending event (and, as a hint for prefetching,
//! its partner). Each node holds the earliest (time, particle) below it; the root is the next
//! event. A node's four children share one
//! 64-byte cache line, so updating a particle's event walks up log4 N lines (half the depth of
//! a binary tree, one line per level) with no allocation. Ties go to the lower particle index,
//! so the event order is fully deterministic.

#[derive(Clone, Copy, Debug, PartialEq)]
struct Node {
    time: f64,
    /// The particle in the low 32 bits; in the high 32 its partner in the pending event
    /// (`u32::MAX` for none), carried in what would be padding so that the event loop can
    /// fetch both particles' records at once. One word, so a node is written and read in
    /// two stores and loads (split fields measured 12 % slower in cache-resident systems:
    /// a load spanning two narrower stores is not forwarded).
    ids: u64,
}

impl Node {
    #[inline(always)]
    fn new(time: f64, particle: usize, hint: u32) -> Self {
        Node {
            time,
            ids: particle as u64 | (hint as u64) << 32,
        }
    }

    #[inline(always)]
    fn particle(&self) -> u32 {
        self.ids as u32
    }

    #[inline(always)]
    fn hint(&self) -> u32 {
        (self.ids >> 32) as u32
    }
}

const EMPTY: Node = Node {
    time: f64::INFINITY,
    ids: u64::MAX,
};

/// Four sibling nodes, aligned to a cache line.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
struct Group([Node; 4]);

impl Group {
    /// The earliest of the four, the leftmost (lowest particle index) on ties.
    #[inline(always)]
    fn best(&self) -> Node {
        let [a, b, c, d] = self.0;
        let ab = if b.time < a.time { b } else { a };
        let cd = if d.time < c.time { d } else { c };
        if cd.time < ab.time {
            cd
        } else {
            ab
        }
    }
}

#[derive(Clone, Debug)]
pub struct EventTree {
    /// All levels, root level first, each starting on its own group; level l holds nodes
    /// k = 0.. at group `start[l] + k / 4`, slot `k % 4`, and node k's children are nodes
    /// 4k..4k+3 of level l + 1. The last level holds the leaves.
    groups: Vec<Group>,
    start: Vec<usize>,
    /// Levels, counted from the leaves (at least the leaves), of [`UNCACHED_GROUPS`] groups
    /// or more.
    uncached: usize,
}

/// A tree level of this many groups (256 KiB, half the L2 cache of one core of the
/// benchmark machine) or more is taken to live outside the cache between updates.
const UNCACHED_GROUPS: usize = 4096;

impl EventTree {
    pub fn new(n: usize) -> Self {
        let mut sizes = vec![n.max(1)];
        while *sizes.last().unwrap_or(&1) > 1 {
            let below = sizes[sizes.len() - 1];
            sizes.push(below.div_ceil(4));
        }
        sizes.reverse();
        let mut start = Vec::with_capacity(sizes.len());
        let mut total = 0;
        for &s in &sizes {
            start.push(total);
            total += s.div_ceil(4);
        }
        let uncached = sizes
            .iter()
            .filter(|&&s| s.div_ceil(4) >= UNCACHED_GROUPS)
            .count()
            .max(1);
        let mut tree = EventTree {
            groups: vec![Group([EMPTY; 4]); total],
            start,
            uncached,
        };
        let leaves = tree.leaf_level();
        for i in 0..n {
            *tree.node_mut(leaves, i) = Node::new(f64::INFINITY, i, u32::MAX);
        }
        tree.rebuild();
        tree
    }

    /// A tree holding `events[i]` = (time, partner hint) for particle i, built bottom-up
    /// in O(N).
    pub fn from_events(events: &[(f64, u32)]) -> Self {
        let mut tree = EventTree::new(events.len());
        let leaves = tree.leaf_level();
        for (i, &(time, hint)) in events.iter().enumerate() {
            *tree.node_mut(leaves, i) = Node::new(time, i, hint);
        }
        tree.rebuild();
        tree
    }

    fn leaf_level(&self) -> usize {
        self.start.len() - 1
    }

    #[inline(always)]
    fn node_mut(&mut self, level: usize, k: usize) -> &mut Node {
        &mut self.groups[self.start[level] + k / 4].0[k % 4]
    }

    /// Groups in `level` (the node count of the level above).
    fn groups_in(&self, level: usize) -> usize {
        self.start
            .get(level + 1)
            .copied()
            .unwrap_or(self.groups.len())
            - self.start[level]
    }

    /// Recompute every inner node from the leaves.
    fn rebuild(&mut self) {
        for level in (0..self.leaf_level()).rev() {
            for k in 0..self.groups_in(level + 1) {
                *self.node_mut(level, k) = self.groups[self.start[level + 1] + k].best();
            }
        }
    }

    /// Heap memory of the nodes, in bytes.
    pub fn heap_bytes(&self) -> usize {
        super::vec_bytes(&self.groups) + super::vec_bytes(&self.start)
    }

    /// Set particle `i`'s pending event time and the partner hint [`EventTree::min`] returns
    /// with it (`u32::MAX` for none; the order never depends on it).
    #[inline]
    pub fn set(&mut self, i: usize, time: f64, hint: u32) {
        let mut level = self.leaf_level();
        let mut k = i;
        *self.node_mut(level, k) = Node::new(time, i, hint);
        while level > 0 {
            let b = self.groups[self.start[level] + k / 4].best();
            level -= 1;
            k /= 4;
            let parent = self.node_mut(level, k);
            if *parent == b {
                break;
            }
            *parent = b;
        }
    }

    /// The earliest pending event: (time, particle).
    #[inline(always)]
    pub fn min(&self) -> (f64, usize) {
        let root = self.groups[0].0[0];
        (root.time, root.particle() as usize)
    }

    /// The partner hint of the earliest pending event.
    #[inline(always)]
    pub fn min_hint(&self) -> u32 {
        self.groups[0].0[0].hint()
    }

    /// The likely next event after the root's, as (particle, partner hint), `u32::MAX` if
    /// there is none: the earliest of the root's three siblings on level 1 (each the earliest
    /// of a quarter of the particles), right in about 3 cases of 4; if `deep` and the tree
    /// has two uncached levels or more, also of the three siblings on level 2 of the root's
    /// own quarter, right in about 15 of 16.
    #[inline(always)]
    pub fn runner_up(&self, deep: bool) -> (u32, u32) {
        let Some(group) = self.groups.get(1) else {
            return (u32::MAX, u32::MAX);
        };
        let root = self.groups[0].0[0].ids;
        let mut best = EMPTY;
        let mut quarter = 0;
        for (k, node) in group.0.iter().enumerate() {
            if node.ids == root {
                quarter = k;
            } else if node.time < best.time {
                best = *node;
            }
        }
        if deep && self.uncached >= 2 {
            if let Some(group) = self
                .start
                .get(2)
                .and_then(|&s| self.groups.get(s + quarter))
            {
                for node in group.0 {
                    if node.ids != root && node.time < best.time {
                        best = node;
                    }
                }
            }
        }
        (best.particle(), best.hint())
    }

    /// Hint the cache to fetch particle `i`'s leaf group and, on the levels too large to
    /// stay cached ([`UNCACHED_GROUPS`]), the groups above it: the lines its next
    /// [`EventTree::set`] reads and writes first (+3-10 % in the 3D benchmark systems of
    /// 1e5 particles and more, where two or three levels qualify).
    #[inline(always)]
    pub fn prefetch_leaf(&self, i: usize) {
        let leaf = self.leaf_level();
        let mut k = i / 4;
        for level in (leaf + 1 - self.uncached..=leaf).rev() {
            super::prefetch(self.groups.as_ptr().wrapping_add(self.start[level] + k));
            k /= 4;
        }
    }

    /// Subtract `dt` from every stored time (clock rebase); order is unchanged.
    pub fn shift(&mut self, dt: f64) {
        for node in self.groups.iter_mut().flat_map(|g| g.0.iter_mut()) {
            node.time -= dt;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The root always holds the smallest time after arbitrary updates, ties to lower index.
    #[test]
    fn root_is_minimum() {
        let mut tree = EventTree::new(5);
        let times = [3.0, 1.0, 4.0, 1.0, 5.0];
        for (i, &t) in times.iter().enumerate() {
            tree.set(i, t, 0);
        }
        assert_eq!(tree.min(), (1.0, 1));
        tree.set(1, 9.0, 0);
        assert_eq!(tree.min(), (1.0, 3));
        tree.set(3, 2.5, 0);
        assert_eq!(tree.min(), (2.5, 3));
        tree.set(4, 0.5, 0);
        assert_eq!(tree.min(), (0.5, 4));
        tree.shift(0.5);
        assert_eq!(tree.min(), (0.0, 4));
    }

    /// The runner-up hint is the earliest particle outside the root's quarter of the leaves
    /// (16 of 64 here), with its partner hint; with no other pending event there is none.
    /// A small tree has no uncached levels, so `deep` changes nothing.
    #[test]
    fn runner_up_is_the_earliest_in_another_quarter() {
        let mut tree = EventTree::new(64);
        for i in 0..64 {
            tree.set(i, 100.0 + i as f64, 1000 + i as u32);
        }
        tree.set(5, 1.0, 7);
        tree.set(9, 2.0, 8);
        tree.set(40, 3.0, 9);
        assert_eq!(tree.min(), (1.0, 5));
        for deep in [false, true] {
            assert_eq!(tree.runner_up(deep), (40, 9));
        }
        tree.set(5, 50.0, 7);
        assert_eq!(
            tree.runner_up(false),
            (40, 9),
            "9 now is the root, in the first quarter"
        );
        assert_eq!(EventTree::new(3).runner_up(true), (u32::MAX, u32::MAX));
    }

    /// In a tree of 65536 leaves (two levels of 4096 groups) the deep guess also looks at
    /// the root's own quarter, one level down (4096 leaves each): 5000 shares the root's
    /// quarter but not its sixteenth, and beats 40000 in another quarter; 9, in the root's
    /// sixteenth, is seen by neither guess.
    #[test]
    fn deep_runner_up_looks_inside_the_roots_quarter() {
        let mut tree = EventTree::new(65536);
        assert_eq!(tree.uncached, 2);
        for i in 0..65536 {
            tree.set(i, 100.0 + i as f64, u32::MAX);
        }
        tree.set(5, 1.0, 7);
        tree.set(9, 1.5, 8);
        tree.set(5000, 2.0, 9);
        tree.set(40000, 3.0, 10);
        assert_eq!(tree.runner_up(true), (5000, 9));
        assert_eq!(tree.runner_up(false), (40000, 10));
    }

    /// Against a linear scan over many sizes (one to three levels, partial groups) and
    /// random updates with many ties: the root is the earliest time, lowest index first.
    #[test]
    fn matches_linear_scan() {
        let mut next = crate::engine::test_lcg(12345);
        let mut rand = move || (next() >> 33) as usize;
        for n in [1, 2, 3, 4, 5, 15, 16, 17, 63, 64, 65, 300] {
            let mut times: Vec<f64> = (0..n).map(|_| (rand() % 7) as f64).collect();
            let events: Vec<(f64, u32)> = times.iter().map(|&t| (t, u32::MAX)).collect();
            let mut tree = EventTree::from_events(&events);
            for _ in 0..500 {
                let i = rand() % n;
                times[i] = (rand() % 7) as f64;
                tree.set(i, times[i], u32::MAX);
                let (t, k) =
                    times
                        .iter()
                        .enumerate()
                        .fold((f64::INFINITY, usize::MAX), |acc, (k, &t)| {
                            if t < acc.0 {
                                (t, k)
                            } else {
                                acc
                            }
                        });
                assert_eq!(tree.min(), (t, k), "n = {n}");
            }
        }
    }
}
