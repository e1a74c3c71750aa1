//! A firmware stand-in for thumbv7m-none-eabi, for code size only (it is never run): one
//! learner, selected by a cargo feature, built and driven by the control loop's decision and
//! update forever. Linked without the runtime crates so that the image holds nothing but the
//! learner's code, its constants and what it pulls from `core`, `libm` and the soft-float
//! routines of `compiler_builtins` (the 68331 has no FPU either).
#![no_std]
#![no_main]

use core::hint::black_box;
use khepera_embedded_budget as budget;

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

/// `learner()`: the learner whose feature is on.
macro_rules! learner_of_feature {
    ($name:ident, $feature:literal, $ty:ty, $new:path) => {
        #[cfg(feature = $feature)]
        fn learner() -> $ty {
            $new(black_box(7))
        }
    };
}
budget::for_each_learner!(learner_of_feature);

/// The entry point: build the learner, then decide and learn forever.
#[unsafe(no_mangle)]
pub extern "C" fn _start() -> ! {
    let mut l = learner();
    let mut i = 0u32;
    loop {
        let c = budget::step(&mut l, black_box(i), true);
        black_box(c);
        i = i.wrapping_add(1);
    }
}
