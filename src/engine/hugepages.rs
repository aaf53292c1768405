//! A global allocator that backs large allocations with transparent huge pages (2 MiB).
//!
//! The engine's arrays at N = 1e5 (particle records, schedules, the event tree, cell lists)
//! span tens of megabytes and are read at random, one event after another; with 4 KiB pages
//! nearly every such read also misses the TLB (2048 entries cover 8 MiB). Where the kernel
//! leaves huge pages to `madvise` (the default of many distributions), allocations of
//! 2 MiB and more are therefore mapped directly, aligned to 2 MiB and advised
//! `MADV_HUGEPAGE` before their first touch (+6-14 % collisions/s in every benchmark system
//! of 35000 particles and more; no change below). Smaller allocations go to the system
//! allocator. Only the binary installs it (`src/main.rs`); elsewhere, and where the kernel
//! declines, the memory is plain pages.

use std::alloc::{GlobalAlloc, Layout, System};

/// Allocations of this size and more are mapped as huge pages.
const HUGE: usize = 2 << 20;

/// The system allocator, with allocations of 2 MiB and more on huge pages (Linux).
pub struct HugePages;

/// Bytes mapped for an allocation of `size` bytes: whole huge pages.
fn mapped_len(size: usize) -> usize {
    size.div_ceil(HUGE) * HUGE
}

#[cfg(target_os = "linux")]
fn is_huge(layout: &Layout) -> bool {
    layout.size() >= HUGE && layout.align() <= HUGE
}

#[cfg(not(target_os = "linux"))]
fn is_huge(_layout: &Layout) -> bool {
    false
}

/// Map `len` bytes (a multiple of [`HUGE`]) aligned to [`HUGE`], zeroed and untouched, and
/// advise huge pages; null on failure.
#[cfg(target_os = "linux")]
fn map_huge(len: usize) -> *mut u8 {
    // SAFETY: an anonymous private mapping with no address hint aliases nothing. The slack
    // of one huge page lets an aligned range of `len` bytes be cut out of it; the unmapped
    // head and tail lie inside the mapping just made, and madvise only advises.
    unsafe {
        let raw = libc::mmap(
            std::ptr::null_mut(),
            len + HUGE,
            libc::PROT_READ | libc::PROT_WRITE,
            libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
            -1,
            0,
        );
        if raw == libc::MAP_FAILED {
            return std::ptr::null_mut();
        }
        let base = raw as usize;
        let start = base.div_ceil(HUGE) * HUGE;
        if start > base {
            libc::munmap(raw, start - base);
        }
        let tail = base + len + HUGE - (start + len);
        if tail > 0 {
            libc::munmap((start + len) as *mut libc::c_void, tail);
        }
        libc::madvise(start as *mut libc::c_void, len, libc::MADV_HUGEPAGE);
        start as *mut u8
    }
}

#[cfg(not(target_os = "linux"))]
fn map_huge(_len: usize) -> *mut u8 {
    std::ptr::null_mut()
}

// SAFETY: every block comes either from `System` with the caller's layout or, when
// `is_huge(layout)`, from `map_huge` with a length that depends on the layout alone, so
// `dealloc` can tell the two apart and return each to where it came from. Mapped memory is
// zeroed, aligned to HUGE (at least the layout's alignment) and at least `size` long.
unsafe impl GlobalAlloc for HugePages {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if is_huge(&layout) {
            map_huge(mapped_len(layout.size()))
        } else {
            // SAFETY: forwarded with the caller's layout, which meets System's contract.
            unsafe { System.alloc(layout) }
        }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if is_huge(&layout) {
            map_huge(mapped_len(layout.size()))
        } else {
            // SAFETY: as in `alloc`.
            unsafe { System.alloc_zeroed(layout) }
        }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        if is_huge(&layout) {
            #[cfg(target_os = "linux")]
            // SAFETY: `ptr` came from `map_huge` with exactly this length.
            unsafe {
                libc::munmap(ptr as *mut libc::c_void, mapped_len(layout.size()));
            }
        } else {
            // SAFETY: `ptr` came from System with this layout.
            unsafe { System.dealloc(ptr, layout) }
        }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: the caller guarantees a valid block and a non-zero size that does not
        // overflow when rounded to the alignment, so the new layout is valid.
        let new = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
        if !is_huge(&layout) && !is_huge(&new) {
            // SAFETY: both sides are System's.
            return unsafe { System.realloc(ptr, layout, new_size) };
        }
        // SAFETY: a fresh block of the new layout; the copy covers the bytes both hold, and
        // the old block is returned with its own layout.
        unsafe {
            let fresh = self.alloc(new);
            if !fresh.is_null() {
                std::ptr::copy_nonoverlapping(ptr, fresh, layout.size().min(new_size));
                self.dealloc(ptr, layout);
            }
            fresh
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Large blocks come back aligned to 2 MiB, zeroed, writable over their whole length,
    /// and survive growing and shrinking across the threshold with their contents.
    #[test]
    fn huge_blocks_round_trip() {
        let a = HugePages;
        let layout = Layout::from_size_align(3 * HUGE + 100, 64).unwrap();
        // SAFETY: a non-zero layout; each block is used within its size and freed once with
        // the layout it has at that moment.
        unsafe {
            let p = a.alloc_zeroed(layout);
            assert!(!p.is_null());
            if cfg!(target_os = "linux") {
                assert_eq!(p as usize % HUGE, 0);
            }
            assert!((0..layout.size()).step_by(4096).all(|k| *p.add(k) == 0));
            *p.add(layout.size() - 1) = 7;
            *p.add(10) = 3;
            let q = a.realloc(p, layout, 1000);
            assert_eq!(*q.add(10), 3);
            let small = Layout::from_size_align(1000, 64).unwrap();
            let r = a.realloc(q, small, 4 * HUGE);
            assert_eq!(*r.add(10), 3);
            a.dealloc(r, Layout::from_size_align(4 * HUGE, 64).unwrap());
        }
    }
}
