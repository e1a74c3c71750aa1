//! Host program for callgrind: `host LEARNER MODE N` runs N decisions (MODE `act`) or N
//! decisions each followed by its update (MODE `step`) of one learner; `host sizes` prints
//! every learner's `size_of`.

use khepera_embedded_budget as budget;
use std::hint::black_box;

fn run<L: budget::Learner>(mut l: L, learn: bool, n: u32) {
    let mut sum = 0i32;
    for i in 0..n {
        let c = budget::step(black_box(&mut l), black_box(i), learn);
        sum = sum.wrapping_add(i32::from(c.left) ^ i32::from(c.right));
    }
    black_box((sum, &l));
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("sizes") {
        macro_rules! size {
            ($name:ident, $feature:literal, $ty:ty, $new:path) => {
                println!("{} {}", stringify!($name), std::mem::size_of::<$ty>());
            };
        }
        budget::for_each_learner!(size);
        return;
    }
    let [_, name, mode, n] = &args[..] else {
        panic!("usage: host sizes | host LEARNER act|step N");
    };
    let learn = mode == "step";
    let n: u32 = n.parse().expect("N");
    macro_rules! go {
        ($name:ident, $feature:literal, $ty:ty, $new:path) => {
            if name == stringify!($name) {
                run($new(7), learn, n);
                return;
            }
        };
    }
    budget::for_each_learner!(go);
    panic!("unknown learner {name}");
}
