//! Where a seeded run starts: the one draw of a start pose, shared by every loop.

use qlearn::SplitRng;
use qlearn::rng::streams;

use crate::arena::Arena;
use crate::pose::Pose;

/// A start anywhere in a box rather than at one of the arena's start poses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeStart {
    /// The box the position is drawn in, `[min_x, min_y, max_x, max_y]`, mm.
    pub within: [f32; 4],
    /// The body's radius, mm; a drawn position must leave it 2 mm clear of every obstacle,
    /// so that the first reading is not a crash.
    pub radius_mm: f32,
}

/// Uniform draws tried before a free start gives up and falls back on the start poses.
const FREE_TRIES: u32 = 10_000;

impl Arena {
    /// The start pose of a run seeded `seed`, drawn from its START stream: with `free`, the
    /// first of up to 10,000 uniform poses (position, then heading) where the body fits;
    /// otherwise, or if none fits, one of the arena's start poses. `None` when that is needed
    /// and the arena has none.
    pub fn draw_start(&self, seed: u64, free: Option<FreeStart>) -> Option<Pose> {
        let mut rng = SplitRng::stream(seed, streams::START);
        if let Some(FreeStart {
            within: b,
            radius_mm,
        }) = free
        {
            for _ in 0..FREE_TRIES {
                let p = [rng.uniform(b[0], b[2]), rng.uniform(b[1], b[3])];
                let heading = rng.uniform(-core::f32::consts::PI, core::f32::consts::PI);
                if self.blocked(radius_mm + 2.0, p).is_none() {
                    return Some(Pose::new(p[0], p[1], heading));
                }
            }
        }
        if self.starts.is_empty() {
            return None;
        }
        Some(self.starts[rng.below(self.starts.len() as u32) as usize])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_listed_start_is_drawn_from_the_seed() {
        let arena = Arena::resolve("a4").unwrap();
        let index = SplitRng::stream(9, streams::START).below(arena.starts.len() as u32);
        assert_eq!(
            arena.draw_start(9, None),
            Some(arena.starts[index as usize])
        );
        let mut bare = arena.clone();
        bare.starts.clear();
        assert_eq!(bare.draw_start(9, None), None);
    }

    #[test]
    fn a_free_start_clears_the_obstacles() {
        let arena = Arena::resolve("a4").unwrap();
        let free = FreeStart {
            within: [-500.0, -500.0, 500.0, 500.0],
            radius_mm: 27.5,
        };
        for seed in 0..20 {
            let p = arena.draw_start(seed, Some(free)).unwrap();
            assert!(arena.blocked(29.5, [p.x, p.y]).is_none(), "{p:?}");
        }
    }
}
