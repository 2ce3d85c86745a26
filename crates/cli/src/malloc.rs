//! glibc's allocator, set for training. By default glibc hands every freed block of 128 KiB or
//! more (one 256 × 256 f32 activation or gradient is 256 KiB, and an update makes dozens) back
//! to the kernel and maps a fresh one on the next request: a page fault per 4 KiB each time, and
//! with two threads each unmapping costs a TLB shootdown across the CPUs. Keeping such blocks in
//! the heap (the same settings given to the `update_time` example through `GLIBC_TUNABLES`) cut
//! its page faults on two threads from 29 000 to 6 900 and its TD3 update by 0.3–1.1 ms;
//! `armgym bench train --threads 2` went from 147 to 152–166 steps/s (results/bench/train.md).
//! One thread gains nothing measurable.

/// Keeps large freed blocks in the heap (mmap threshold 64 MiB, trim threshold 1 GiB, top pad
/// 64 MiB). Call once, first thing in `main`, before any thread starts. A no-op where the C
/// library is not glibc.
pub fn keep_freed_blocks() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: `mallopt` only changes glibc's allocator parameters; it is called before any other
    // thread exists, and a rejected value leaves glibc's default in place.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 64 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 1 << 30);
        libc::mallopt(libc::M_TOP_PAD, 64 << 20);
    }
}
