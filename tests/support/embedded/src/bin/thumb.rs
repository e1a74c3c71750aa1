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

#[cfg(feature = "qtable")]
fn learner() -> budget::QTable {
    budget::qtable(black_box(7))
}
#[cfg(feature = "hamming1")]
fn learner() -> budget::Hamming {
    budget::hamming1(black_box(7))
}
#[cfg(feature = "hamming2")]
fn learner() -> budget::Hamming {
    budget::hamming2(black_box(7))
}
#[cfg(feature = "cluster")]
fn learner() -> budget::Clustering {
    budget::cluster(black_box(7))
}
#[cfg(feature = "dyna")]
fn learner() -> budget::DynaQ {
    budget::dyna(black_box(7))
}
#[cfg(feature = "qcon")]
fn learner() -> budget::Qcon {
    budget::qcon(black_box(7))
}
#[cfg(feature = "mlp")]
fn learner() -> budget::CompetitiveMlp {
    budget::mlp(black_box(7))
}
#[cfg(feature = "som")]
fn learner() -> budget::QKohon {
    budget::som(black_box(7))
}
#[cfg(feature = "som_qvec")]
fn learner() -> budget::QVecKohon {
    budget::som_qvec(black_box(7))
}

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
