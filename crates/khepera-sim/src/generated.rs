//! Generated arenas: `gen:STYLE:SEED` or `gen:STYLE:SEED:WxH`, drawn from one seed.
//!
//! ```text
//! gen:clutter:7             the clutter style, seed 7, its size drawn from the seed
//! gen:rooms:3:1000x800      the rooms style, seed 3, 1000 mm wide and 800 mm high
//! ```
//!
//! - `STYLE` is one of [`Style::ALL`]: `rooms` (a grid of rooms, each wall with a door, a few
//!   pillars inside), `pillars` (cylinders on a jittered grid), `clutter` (cylinders, turned
//!   boxes and convex polygons strewn about), `corridors` (a serpentine of baffles).
//! - `SEED` is a whole number (`u64`). Every random choice of the arena (its size unless
//!   given, its layout, its start poses) is a draw from the stream
//!   [`qlearn::rng::streams::ARENA`] of that seed, so the same spec is the same arena on every
//!   machine. The style is not part of the seed: `gen:rooms:3` and `gen:pillars:3` have the
//!   same drawn size.
//! - `WxH` is the size of the rectangular walls in whole millimetres, each side from
//!   [`MIN_SIDE_MM`] (A4's short side) to [`MAX_SIDE_MM`]. Without it the width is drawn from
//!   297 mm (A4's long side) to 2000 mm and the height from 210 mm to 2000 mm.
//!
//! The walls are the rectangle from (0, 0) to (W, H). Every obstacle placed free (a pillar, a
//! clutter item) keeps a [`passage`] (the robot's diameter and twice [`MARGIN_MM`]) from the
//! walls and from every other obstacle, and every door and corridor is wider than the robot,
//! so the free space is connected: the robot can reach every start pose from every other. The
//! [`START_POSES`] start poses are drawn until the body with [`START_MARGIN_MM`] to spare is
//! clear of the walls and of every obstacle ([`Arena::blocked`]). The result is validated
//! ([`Arena::validate`]) for the default body.
//!
//! A list or range of specs (`gen:clutter:1..50`) is expanded by [`crate::arena_list`].

use qlearn::SplitRng;
use qlearn::rng::streams;

use crate::arena::Arena;
use crate::config::BodyConfig;
use crate::error::ArenaError;
use crate::obstacle::Obstacle;
use crate::pose::Pose;

/// The prefix that marks a generated arena's spec.
pub const PREFIX: &str = "gen:";
/// The shortest side of a generated arena, mm (A4's short side).
pub const MIN_SIDE_MM: u32 = 210;
/// The longest side of a generated arena, mm.
pub const MAX_SIDE_MM: u32 = 2_000;
/// The clearance beyond the robot's body kept on each side of it in the narrowest passage
/// between obstacles, mm.
pub const MARGIN_MM: f32 = 10.0;
/// The clearance beyond the robot's body at a start pose, mm: most of the sensors' 50 mm
/// range, so that a run starts with readings near 0 rather than against an obstacle.
pub const START_MARGIN_MM: f32 = 30.0;
/// The start poses of a generated arena.
pub const START_POSES: usize = 5;
/// The thickness of the rooms' walls and the corridors' baffles, mm.
const WALL_MM: f32 = 10.0;
/// Random placements tried per obstacle before the generator gives it up.
const TRIES_PER_OBSTACLE: u32 = 40;
/// Random positions tried before the generator gives up on a start pose.
const START_TRIES: u32 = 20_000;

/// The styles of generated arenas.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Style {
    /// A grid of rooms joined by a door in every wall, with a few pillars inside.
    Rooms,
    /// Cylinders on a jittered grid.
    Pillars,
    /// Cylinders, turned boxes and convex polygons strewn about.
    Clutter,
    /// A serpentine corridor of baffles, alternately joined to either wall.
    Corridors,
}

impl Style {
    /// Every style, in the order `khepera arenas` lists them.
    pub const ALL: [Self; 4] = [Self::Rooms, Self::Pillars, Self::Clutter, Self::Corridors];

    /// The style's name in a spec.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rooms => "rooms",
            Self::Pillars => "pillars",
            Self::Clutter => "clutter",
            Self::Corridors => "corridors",
        }
    }

    /// The style named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// What an arena of the style holds.
    pub fn description(self) -> &'static str {
        match self {
            Self::Rooms => "a grid of rooms, a door in every wall, a few pillars inside",
            Self::Pillars => "cylinders on a jittered grid",
            Self::Clutter => "cylinders, turned boxes and convex polygons strewn about",
            Self::Corridors => "a serpentine corridor of baffles",
        }
    }

    fn names() -> String {
        Self::ALL.map(Self::name).join(", ")
    }
}

/// A parsed spec: `gen:STYLE:SEED[:WxH]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Spec {
    /// The style.
    pub style: Style,
    /// The seed of every draw.
    pub seed: u64,
    /// The walls' width and height, mm, when given rather than drawn.
    pub size: Option<[u32; 2]>,
}

impl Spec {
    /// Parses `spec` (which starts with [`PREFIX`]); the error names the part that is wrong.
    pub fn parse(spec: &str) -> Result<Self, ArenaError> {
        let parts = split(spec)?;
        let seed = parts.seed.parse::<u64>().map_err(|_| {
            bad(
                spec,
                "seed",
                format!("`{}` is not a whole number (0 to {})", parts.seed, u64::MAX),
            )
        })?;
        Ok(Self {
            style: parts.style,
            seed,
            size: parts.size,
        })
    }

    /// The spec's canonical text: `gen:STYLE:SEED`, with `:WxH` when the size is given.
    pub fn text(&self) -> String {
        let mut text = format!("{PREFIX}{}:{}", self.style.name(), self.seed);
        if let Some([w, h]) = self.size {
            text += &format!(":{w}x{h}");
        }
        text
    }
}

/// The parts of a spec with the seed still as text (a number, or a range for
/// [`crate::arena_list`]).
pub(crate) struct Parts<'a> {
    pub style: Style,
    pub seed: &'a str,
    pub size: Option<[u32; 2]>,
}

/// Splits `spec` into its parts, checking the style and the size.
pub(crate) fn split(spec: &str) -> Result<Parts<'_>, ArenaError> {
    let Some(rest) = spec.strip_prefix(PREFIX) else {
        return Err(bad(
            spec,
            "prefix",
            format!("does not start with `{PREFIX}`"),
        ));
    };
    let parts: Vec<&str> = rest.split(':').collect();
    if parts.len() < 2 || parts.len() > 3 {
        return Err(bad(
            spec,
            "spec",
            format!(
                "expected `{PREFIX}STYLE:SEED` or `{PREFIX}STYLE:SEED:WxH` (styles: {})",
                Style::names()
            ),
        ));
    }
    let style = Style::from_name(parts[0]).ok_or_else(|| {
        bad(
            spec,
            "style",
            format!(
                "unknown style `{}`, expected one of {}",
                parts[0],
                Style::names()
            ),
        )
    })?;
    let size = parts.get(2).map(|s| parse_size(spec, s)).transpose()?;
    Ok(Parts {
        style,
        seed: parts[1],
        size,
    })
}

fn parse_size(spec: &str, text: &str) -> Result<[u32; 2], ArenaError> {
    let sides: Option<Vec<u32>> = text
        .split_once('x')
        .map(|(w, h)| [w, h].iter().filter_map(|s| s.parse().ok()).collect());
    let Some([w, h]) = sides.and_then(|s| <[u32; 2]>::try_from(s).ok()) else {
        return Err(bad(
            spec,
            "size",
            format!("`{text}` is not WIDTHxHEIGHT in whole millimetres (e.g. 1000x800)"),
        ));
    };
    for (side, v) in [("width", w), ("height", h)] {
        if !(MIN_SIDE_MM..=MAX_SIDE_MM).contains(&v) {
            return Err(bad(
                spec,
                "size",
                format!(
                    "the {side} {v} mm is outside {MIN_SIDE_MM} to {MAX_SIDE_MM} mm (a generated \
                     arena holds the robot from A4's short side up)"
                ),
            ));
        }
    }
    Ok([w, h])
}

pub(crate) fn bad(spec: &str, part: &str, reason: String) -> ArenaError {
    ArenaError::Spec {
        spec: spec.to_owned(),
        part: part.to_owned(),
        reason,
    }
}

/// The clearance kept between obstacles placed free, and between them and the walls, mm: the
/// robot's diameter and a margin on each side.
pub fn passage(body: &BodyConfig) -> f32 {
    2.0 * (body.radius_mm + MARGIN_MM)
}

/// The arena of `spec` (which starts with [`PREFIX`]), for the default body.
pub fn generate(spec: &str) -> Result<Arena, ArenaError> {
    let parsed = Spec::parse(spec)?;
    let body = BodyConfig::default();
    let arena = build(&parsed, &body).map_err(|reason| bad(spec, "layout", reason))?;
    arena.validate(&body)?;
    Ok(arena)
}

/// An arena under construction: its walls' size, what is placed so far, the draws.
struct Layout {
    size: [f32; 2],
    obstacles: Vec<Obstacle>,
    rng: SplitRng,
    passage: f32,
}

impl Layout {
    /// Whether an obstacle within the circle (`center`, `radius`) keeps a passage from the
    /// walls and from every obstacle placed.
    fn clear(&self, center: [f32; 2], radius: f32) -> bool {
        let room = radius + self.passage;
        center[0] >= room
            && center[1] >= room
            && center[0] <= self.size[0] - room
            && center[1] <= self.size[1] - room
            && self
                .obstacles
                .iter()
                .all(|o| o.signed_distance(center) >= room)
    }

    /// Places up to `count` obstacles drawn by `draw` (its bounding circle's radius, and the
    /// obstacle around a centre), each where it keeps a passage, giving up on one after
    /// [`TRIES_PER_OBSTACLE`] draws.
    fn scatter(&mut self, count: u32, draw: &mut dyn FnMut(&mut SplitRng) -> Shape) {
        for _ in 0..count {
            for _ in 0..TRIES_PER_OBSTACLE {
                let shape = draw(&mut self.rng);
                let center = [
                    round(self.rng.uniform(0.0, self.size[0])),
                    round(self.rng.uniform(0.0, self.size[1])),
                ];
                if self.clear(center, shape.radius) {
                    self.obstacles.push((shape.place)(center));
                    break;
                }
            }
        }
    }

    /// A wall board (a box) from `a` to `b`, axis-aligned.
    fn board(&mut self, a: [f32; 2], b: [f32; 2]) {
        let (lo, hi) = (
            [a[0].min(b[0]), a[1].min(b[1])],
            [a[0].max(b[0]), a[1].max(b[1])],
        );
        if hi[0] - lo[0] <= 0.0 || hi[1] - lo[1] <= 0.0 {
            return;
        }
        let size = [hi[0] - lo[0], hi[1] - lo[1]];
        self.obstacles.push(Obstacle::Box {
            center: [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0],
            size,
            angle_deg: 0.0,
        });
    }
}

/// A drawn obstacle: the radius of a circle around its centre that holds it, and the obstacle
/// at a centre.
struct Shape {
    radius: f32,
    place: Box<dyn Fn([f32; 2]) -> Obstacle>,
}

/// To a tenth of a millimetre, so that the arena prints as it is.
fn round(v: f32) -> f32 {
    (v * 10.0).round() / 10.0
}

fn build(spec: &Spec, body: &BodyConfig) -> Result<Arena, String> {
    let mut rng = SplitRng::stream(spec.seed, streams::ARENA);
    // The size is always drawn first, so that giving it does not shift the layout's draws.
    let drawn = [
        rng.uniform(297.0, MAX_SIDE_MM as f32).round(),
        rng.uniform(MIN_SIDE_MM as f32, MAX_SIDE_MM as f32).round(),
    ];
    let size = spec.size.map_or(drawn, |[w, h]| [w as f32, h as f32]);
    let mut layout = Layout {
        size,
        obstacles: Vec::new(),
        rng,
        passage: passage(body),
    };
    match spec.style {
        Style::Rooms => rooms(&mut layout),
        Style::Pillars => pillars(&mut layout),
        Style::Clutter => clutter(&mut layout),
        Style::Corridors => corridors(&mut layout),
    }
    let mut arena = Arena {
        name: spec.text(),
        walls: vec![[0.0, 0.0], [size[0], 0.0], size, [0.0, size[1]]],
        obstacles: layout.obstacles,
        starts: Vec::new(),
    };
    let clear = body.radius_mm + START_MARGIN_MM;
    let mut rng = layout.rng;
    for _ in 0..START_TRIES {
        if arena.starts.len() == START_POSES {
            break;
        }
        let p = [
            round(rng.uniform(0.0, size[0])),
            round(rng.uniform(0.0, size[1])),
        ];
        let heading = rng.uniform(-180.0, 180.0).round();
        if arena.blocked(clear, p).is_none() {
            arena.starts.push(Pose::from_degrees(p[0], p[1], heading));
        }
    }
    if arena.starts.is_empty() {
        return Err(format!(
            "no start pose clear by {clear} mm found in {START_TRIES} draws"
        ));
    }
    Ok(arena)
}

/// The arena's area over `per` mm², at least `min`.
fn count(layout: &Layout, per: f32, min: u32) -> u32 {
    ((layout.size[0] * layout.size[1] / per) as u32).max(min)
}

fn cylinder(radius: f32) -> Shape {
    Shape {
        radius,
        place: Box::new(move |center| Obstacle::Cylinder { center, radius }),
    }
}

fn pillars(layout: &mut Layout) {
    let pitch = layout.rng.uniform(110.0, 300.0);
    let base = layout.rng.uniform(8.0, 35.0);
    let share = layout.rng.uniform(0.4, 0.9);
    let [w, h] = layout.size;
    let (nx, ny) = ((w / pitch) as u32, (h / pitch) as u32);
    for i in 0..=nx {
        for j in 0..=ny {
            let keep = layout.rng.unit() < share;
            let radius = round(base * layout.rng.uniform(0.8, 1.2));
            let jitter = [
                layout.rng.symmetric(0.3 * pitch),
                layout.rng.symmetric(0.3 * pitch),
            ];
            let center = [
                round(pitch * (i as f32 + 0.5) + jitter[0]),
                round(pitch * (j as f32 + 0.5) + jitter[1]),
            ];
            if keep && layout.clear(center, radius) {
                layout.obstacles.push(Obstacle::Cylinder { center, radius });
            }
        }
    }
    // A small arena whose grid kept nothing still gets a pillar somewhere.
    if layout.obstacles.is_empty() {
        layout.scatter(1, &mut |_| cylinder(round(base)));
    }
}

fn clutter(layout: &mut Layout) {
    let per = layout.rng.uniform(25_000.0, 60_000.0);
    let n = count(layout, per, 1);
    layout.scatter(n, &mut |rng| match rng.below(3) {
        0 => cylinder(round(rng.uniform(8.0, 40.0))),
        1 => {
            let size = [
                round(rng.uniform(20.0, 120.0)),
                round(rng.uniform(20.0, 120.0)),
            ];
            let angle_deg = rng.uniform(0.0, 180.0).round();
            Shape {
                radius: 0.5 * size[0].hypot(size[1]),
                place: Box::new(move |center| Obstacle::Box {
                    center,
                    size,
                    angle_deg,
                }),
            }
        }
        _ => {
            // Vertices on a circle at increasing angles, each step at least 0.6 of an even
            // share of the turn: always convex, never aligned.
            let sides = 3 + rng.below(5);
            let radius = round(rng.uniform(20.0, 60.0));
            let step = core::f32::consts::TAU / sides as f32;
            let base = rng.uniform(0.0, step);
            let angles: Vec<f32> = (0..sides)
                .map(|k| base + step * k as f32 + rng.symmetric(0.2 * step))
                .collect();
            Shape {
                radius,
                place: Box::new(move |c| Obstacle::Polygon {
                    points: angles
                        .iter()
                        .map(|&a| {
                            let (s, co) = libm::sincosf(a);
                            [round(c[0] + radius * co), round(c[1] + radius * s)]
                        })
                        .collect(),
                }),
            }
        }
    });
}

/// The door of a wall segment from `from` to `to` along one axis: its start and end, somewhere
/// along the segment with a passage to spare at both ends.
fn door(layout: &mut Layout, from: f32, to: f32) -> (f32, f32) {
    let length = to - from;
    let width = layout
        .rng
        .uniform(layout.passage + 25.0, layout.passage + 90.0)
        .min(length - 2.0 * WALL_MM);
    let slack = (length - width - 2.0 * WALL_MM).max(0.0);
    let start = round(from + WALL_MM + layout.rng.uniform(0.0, slack));
    (start, round(start + width))
}

fn rooms(layout: &mut Layout) {
    let [w, h] = layout.size;
    let room = layout.rng.uniform(300.0, 700.0);
    let mut nx = ((w / room).round() as u32).clamp(1, 4);
    let mut ny = ((h / room).round() as u32).clamp(1, 4);
    // At least two rooms, side by side along the longer side.
    if nx * ny == 1 {
        if w >= h {
            nx = 2;
        } else {
            ny = 2;
        }
    }
    let line = |n: u32, side: f32, k: u32, jitter: f32| {
        round(side * k as f32 / n as f32 + jitter * side / n as f32)
    };
    // The n + 1 lines across `side`: its two ends and the inner lines, jittered.
    let mut lines = |n: u32, side: f32| -> Vec<f32> {
        (0..=n)
            .map(|k| match k {
                0 => 0.0,
                k if k == n => side,
                k => line(n, side, k, layout.rng.symmetric(0.15)),
            })
            .collect()
    };
    let xs = lines(nx, w);
    let ys = lines(ny, h);
    // Each inner wall runs the whole width (or height), one board per room it borders, with a
    // door in every board.
    for &x in &xs[1..xs.len() - 1] {
        for j in 0..ny as usize {
            let (a, b) = door(layout, ys[j], ys[j + 1]);
            layout.board([x - WALL_MM / 2.0, ys[j]], [x + WALL_MM / 2.0, a]);
            layout.board([x - WALL_MM / 2.0, b], [x + WALL_MM / 2.0, ys[j + 1]]);
        }
    }
    for &y in &ys[1..ys.len() - 1] {
        for i in 0..nx as usize {
            let (a, b) = door(layout, xs[i], xs[i + 1]);
            layout.board([xs[i], y - WALL_MM / 2.0], [a, y + WALL_MM / 2.0]);
            layout.board([b, y - WALL_MM / 2.0], [xs[i + 1], y + WALL_MM / 2.0]);
        }
    }
    let n = count(layout, 200_000.0, 0);
    layout.scatter(n, &mut |rng| cylinder(round(rng.uniform(10.0, 40.0))));
}

fn corridors(layout: &mut Layout) {
    // Baffles across the shorter side would make a long narrow serpentine; across the longer
    // side, a short wide one. The draw picks the axis.
    let across_x = layout.rng.unit() < 0.5;
    let [w, h] = layout.size;
    let (length, span) = if across_x { (w, h) } else { (h, w) };
    let spacing = layout.rng.uniform(130.0, 260.0);
    let n = ((span / spacing) as u32).saturating_sub(1).max(1);
    let pitch = span / (n + 1) as f32;
    let first_left = layout.rng.unit() < 0.5;
    for k in 1..=n {
        let at = round(pitch * k as f32);
        let gap = round(
            layout
                .rng
                .uniform(layout.passage + 35.0, layout.passage + 110.0),
        );
        let from_start = (k % 2 == 1) == first_left;
        let (a, b) = if from_start {
            (0.0, length - gap)
        } else {
            (gap, length)
        };
        let (lo, hi) = ([a, at - WALL_MM / 2.0], [b, at + WALL_MM / 2.0]);
        if across_x {
            layout.board(lo, hi);
        } else {
            layout.board([lo[1], lo[0]], [hi[1], hi[0]]);
        }
    }
    let n = count(layout, 250_000.0, 0);
    layout.scatter(n, &mut |rng| cylinder(round(rng.uniform(8.0, 25.0))));
}
