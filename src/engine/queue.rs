//! Event scheduler: a complete binary (tournament) tree over the particles, one leaf each,
//! holding the time of the particle's single pending event. Updating a particle's event is one
//! walk up the tree (log2 N comparisons, no allocation); the root is the next event. Ties go to
//! the lower particle index, so the event order is fully deterministic.

#[derive(Clone, Debug)]
pub struct EventTree {
    leaves: usize,
    /// Node k holds (time, particle) of the earliest leaf below it; root at 1, leaf i at
    /// `leaves + i`.
    nodes: Vec<(f64, u32)>,
}

impl EventTree {
    pub fn new(n: usize) -> Self {
        let leaves = n.max(1).next_power_of_two();
        let mut nodes = vec![(f64::INFINITY, u32::MAX); 2 * leaves];
        for (i, node) in nodes[leaves..leaves + n].iter_mut().enumerate() {
            node.1 = i as u32;
        }
        let mut tree = EventTree { leaves, nodes };
        for k in (1..leaves).rev() {
            tree.nodes[k] = tree.better(2 * k);
        }
        tree
    }

    /// A tree holding `times[i]` for particle i, built bottom-up in O(N).
    pub fn from_times(times: &[f64]) -> Self {
        let mut tree = EventTree::new(times.len());
        for (i, &t) in times.iter().enumerate() {
            tree.nodes[tree.leaves + i].0 = t;
        }
        for k in (1..tree.leaves).rev() {
            tree.nodes[k] = tree.better(2 * k);
        }
        tree
    }

    #[inline(always)]
    fn better(&self, left: usize) -> (f64, u32) {
        let (l, r) = (self.nodes[left], self.nodes[left + 1]);
        if l.0 <= r.0 {
            l
        } else {
            r
        }
    }

    /// Heap memory of the nodes, in bytes.
    pub fn heap_bytes(&self) -> usize {
        super::vec_bytes(&self.nodes)
    }

    /// Set particle `i`'s pending event time.
    #[inline]
    pub fn set(&mut self, i: usize, time: f64) {
        let mut k = self.leaves + i;
        self.nodes[k].0 = time;
        while k > 1 {
            k >>= 1;
            let b = self.better(2 * k);
            if self.nodes[k] == b {
                break;
            }
            self.nodes[k] = b;
        }
    }

    /// The earliest pending event: (time, particle).
    #[inline(always)]
    pub fn min(&self) -> (f64, usize) {
        let (t, i) = self.nodes[1];
        (t, i as usize)
    }

    /// Subtract `dt` from every stored time (clock rebase); order is unchanged.
    pub fn shift(&mut self, dt: f64) {
        for node in &mut self.nodes {
            node.0 -= dt;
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
            tree.set(i, t);
        }
        assert_eq!(tree.min(), (1.0, 1));
        tree.set(1, 9.0);
        assert_eq!(tree.min(), (1.0, 3));
        tree.set(3, 2.5);
        assert_eq!(tree.min(), (2.5, 3));
        tree.set(4, 0.5);
        assert_eq!(tree.min(), (0.5, 4));
        tree.shift(0.5);
        assert_eq!(tree.min(), (0.0, 4));
    }
}
