//! Flushing subnormal floats to zero on the CPU threads that train.
//!
//! Adam's moment estimates of a parameter whose gradient stays zero (a ReLU unit that no
//! longer fires) decay by β₁ = 0.9 and β₂ = 0.999 per step into the subnormal range, where they
//! sit for thousands of steps; every x86 operation on a subnormal takes a microcode assist, about
//! a hundred times the normal cost. Profiled on a UR3 E1 TD3 run, half the update time went to
//! Adam's scalar multiplications for exactly that reason. Setting the SSE control register's
//! flush-to-zero and denormals-are-zero bits treats those values (below 1.2e-38 in f32,
//! 2.2e-308 in f64) as zero, which no network or kinematic quantity here can tell apart.

/// Sets flush-to-zero and denormals-are-zero for the calling thread (x86-64; elsewhere
/// nothing). The setting is per thread: call it on every thread that runs Burn operations
/// ([`crate::run::set_threads`] does so for rayon's workers and the caller).
pub fn flush_denormals() {
    #[cfg(target_arch = "x86_64")]
    {
        // MXCSR bit 15: flush to zero (results); bit 6: denormals are zero (inputs).
        const FTZ_DAZ: u32 = 0x8040;
        let mut csr: u32 = 0;
        // SAFETY: stmxcsr/ldmxcsr read and write the calling thread's SSE control register;
        // setting the FTZ and DAZ bits changes only how subnormal values are rounded.
        unsafe {
            std::arch::asm!("stmxcsr [{}]", in(reg) &mut csr, options(nostack));
            csr |= FTZ_DAZ;
            std::arch::asm!("ldmxcsr [{}]", in(reg) &csr, options(nostack, readonly));
        }
    }
}

/// Whether the calling thread flushes subnormals to zero (x86-64; elsewhere `false`).
pub fn flushes_denormals() -> bool {
    // A subnormal input read as zero (DAZ) or a subnormal result written as zero (FTZ).
    let tiny = std::hint::black_box(f32::MIN_POSITIVE);
    let half = std::hint::black_box(0.5f32);
    tiny * half == 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn flushing_is_per_thread_and_zeroes_subnormals() {
        // A fresh thread starts with IEEE behaviour: a subnormal result survives.
        std::thread::spawn(|| {
            assert!(!flushes_denormals());
            let tiny = std::hint::black_box(f32::MIN_POSITIVE);
            assert!(tiny * std::hint::black_box(0.5f32) > 0.0);
            flush_denormals();
            assert!(flushes_denormals());
            // Normal values are untouched.
            let x = std::hint::black_box(1.5e-30f32);
            assert_eq!(x * std::hint::black_box(2.0f32), 3.0e-30);
        })
        .join()
        .expect("thread ran");
    }
}
