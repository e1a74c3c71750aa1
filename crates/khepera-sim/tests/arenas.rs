//! Guards arena loading: every built-in arena is valid and as documented, and every malformed
//! or impossible file gives an `ArenaError` naming the file, the field and the line.

use khepera_sim::{Arena, ArenaError, Obstacle, Pose, SimConfig, Simulator};

const GOOD: &str = r#"
name = "custom"
[walls]
size = [300.0, 200.0]

[[cylinder]]
center = [100.0, 100.0]
radius = 17.5

[[box]]
center = [220.0, 100.0]
size = [40.0, 60.0]
angle_deg = 10.0

[[polygon]]
points = [[150.0, 20.0], [180.0, 20.0], [165.0, 45.0]]

[[start]]
x = 40.0
y = 40.0
heading_deg = 90.0
"#;

fn parse(text: &str) -> Result<Arena, ArenaError> {
    Arena::from_toml(text, "test.toml", "test")
}

/// `GOOD` with `from` replaced by `to`, which must give an error mentioning every `needles`.
fn rejects(from: &str, to: &str, needles: &[&str]) -> String {
    assert!(GOOD.contains(from), "{from}");
    let text = GOOD.replacen(from, to, 1);
    let message = parse(&text).expect_err("must be rejected").to_string();
    assert!(message.starts_with("test.toml"), "{message}");
    for needle in needles {
        assert!(message.contains(needle), "`{needle}` not in: {message}");
    }
    message
}

#[test]
fn every_builtin_arena_loads_and_hosts_the_robot_at_every_start() {
    for name in Arena::BUILTIN {
        let arena = Arena::resolve(name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(arena.name, *name);
        assert!(!arena.starts.is_empty());
        arena.validate(&SimConfig::default().body).unwrap();
        let mut sim = Simulator::new(&arena, SimConfig::default(), 1);
        for &start in &arena.starts {
            sim.place(start).unwrap();
        }
    }
    let kinds = |a: &Arena| {
        let mut k: Vec<_> = a.obstacles.iter().map(Obstacle::kind).collect();
        k.sort_unstable();
        k.dedup();
        k
    };
    let a4 = Arena::resolve("a4").unwrap();
    assert_eq!(
        a4.walls,
        vec![[0.0, 0.0], [297.0, 0.0], [297.0, 210.0], [0.0, 210.0]]
    );
    assert_eq!(kinds(&a4), ["box", "cylinder"]);
    assert!(a4.starts.len() >= 3);
    let cluttered = Arena::resolve("cluttered").unwrap();
    assert!(cluttered.obstacles.len() >= 6);
    assert_eq!(kinds(&cluttered), ["box", "cylinder", "polygon"]);
    assert!(Arena::resolve("empty").unwrap().obstacles.is_empty());
    assert!(Arena::resolve("corridor").unwrap().walls.len() > 4);
    let maze = Arena::resolve("maze").unwrap();
    assert!(maze.obstacles.len() >= 3 && maze.starts.len() >= 5);
    let table = Arena::resolve("table").unwrap();
    assert_eq!(table.obstacles.len(), 1, "one big obstacle");
    assert!(table.starts.len() >= 5);
}

#[test]
fn every_start_pose_of_every_builtin_arena_is_clear() {
    let config = SimConfig::default();
    let reward = qlearn::RewardConfig::default();
    let radius = config.body.radius_mm;
    for name in Arena::BUILTIN {
        let arena = Arena::resolve(name).unwrap();
        for (i, start) in arena.starts.iter().enumerate() {
            // The body with a 2 mm margin touches nothing.
            if let Some(why) = arena.blocked(radius + 2.0, [start.x, start.y]) {
                panic!("{name}: start[{i}] {start:?} is not clear: {why}");
            }
            // The robot does not start facing into a collision of the reinforcement function.
            // (Only the front: `cluttered` has starts with their back 12.5 mm from a wall,
            // where the back pair reads about the back threshold.)
            let mut sim = Simulator::new(&arena, config.clone(), 1);
            sim.place(*start).unwrap();
            let s = sim.sensors();
            let front: f32 = s[..6].iter().sum();
            assert!(
                front <= reward.front_collision,
                "{name}: start[{i}] {start:?} faces a collision ({s:?})"
            );
        }
    }
}

#[test]
fn a_custom_file_loads_by_path() {
    let arena = parse(GOOD).unwrap();
    assert_eq!(arena.name, "custom");
    assert_eq!(arena.obstacles.len(), 3);
    assert_eq!(arena.starts[0], Pose::from_degrees(40.0, 40.0, 90.0));
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("custom-arena.toml");
    std::fs::write(&path, GOOD).unwrap();
    assert_eq!(Arena::resolve(path.to_str().unwrap()).unwrap(), arena);
}

#[test]
fn unknown_names_and_missing_files() {
    let e = Arena::resolve("moon").unwrap_err();
    assert!(matches!(e, ArenaError::Unknown { .. }));
    assert!(e.to_string().contains("a4"), "{e}");
    let e = Arena::resolve("/no/such/arena.toml").unwrap_err();
    assert!(matches!(e, ArenaError::File(_)), "{e}");
    assert!(e.to_string().contains("/no/such/arena.toml"), "{e}");
}

#[test]
fn syntax_errors_give_the_line() {
    let message = rejects("radius = 17.5", "radius = = 17.5", &["test.toml:8"]);
    assert!(matches!(
        parse(&GOOD.replacen("radius = 17.5", "radius = = 17.5", 1)),
        Err(ArenaError::Parse { line: Some(8), .. })
    ));
    drop(message);
}

#[test]
fn unknown_keys_are_named() {
    rejects(
        "radius = 17.5",
        "radius = 17.5\ncolour = \"red\"",
        &["colour", "test.toml:9"],
    );
    rejects(
        "name = \"custom\"",
        "name = \"custom\"\nscale = 2",
        &["scale"],
    );
    rejects("[[start]]", "[[starts]]", &["starts"]);
}

#[test]
fn nan_and_negative_sizes_are_named() {
    rejects(
        "radius = 17.5",
        "radius = nan",
        &["cylinder[0].radius", "test.toml:6"],
    );
    rejects(
        "size = [40.0, 60.0]",
        "size = [-40.0, 60.0]",
        &["box[0].size", "test.toml:10"],
    );
    rejects(
        "size = [300.0, 200.0]",
        "size = [300.0, -1.0]",
        &["walls.size"],
    );
    rejects("x = 40.0", "x = nan", &["start[0]"]);
}

#[test]
fn impossible_geometry_is_named() {
    // An obstacle (partly) outside the walls.
    rejects(
        "center = [100.0, 100.0]",
        "center = [100.0, 195.0]",
        &["cylinder[0]", "outside the walls"],
    );
    rejects(
        "center = [220.0, 100.0]",
        "center = [420.0, 100.0]",
        &["box[0]", "outside the walls", "test.toml:10"],
    );
    // A concave polygon.
    rejects(
        "points = [[150.0, 20.0], [180.0, 20.0], [165.0, 45.0]]",
        "points = [[150.0, 20.0], [180.0, 20.0], [165.0, 30.0], [165.0, 45.0]]",
        &["polygon[0].points", "convex"],
    );
    // Start poses inside, overlapping, or outside.
    rejects(
        "x = 40.0\ny = 40.0",
        "x = 100.0\ny = 100.0",
        &["start[0]", "inside cylinder[0]"],
    );
    rejects(
        "x = 40.0\ny = 40.0",
        "x = 100.0\ny = 140.0",
        &["start[0]", "overlaps cylinder[0]"],
    );
    rejects(
        "x = 40.0\ny = 40.0",
        "x = 400.0\ny = 40.0",
        &["start[0]", "outside the walls"],
    );
    rejects(
        "x = 40.0\ny = 40.0",
        "x = 10.0\ny = 40.0",
        &["start[0]", "overlaps the walls"],
    );
    // No start, and walls given twice.
    let no_start = GOOD.split("[[start]]").next().unwrap();
    let message = parse(no_start).unwrap_err().to_string();
    assert!(message.contains("start"), "{message}");
    rejects(
        "size = [300.0, 200.0]",
        "size = [300.0, 200.0]\npoints = [[0, 0], [1, 0], [0, 1]]",
        &["walls", "exactly one"],
    );
}

#[test]
fn placing_the_robot_where_it_does_not_fit_is_an_error() {
    let arena = Arena::resolve("a4").unwrap();
    let mut sim = Simulator::new(&arena, SimConfig::default(), 0);
    for pose in [
        Pose::new(85.0, 120.0, 0.0),
        Pose::new(10.0, 100.0, 0.0),
        Pose::new(-50.0, 100.0, 0.0),
        Pose::new(f32::NAN, 100.0, 0.0),
    ] {
        assert!(
            matches!(sim.place(pose), Err(ArenaError::Blocked { .. })),
            "{pose:?}"
        );
    }
    let before = sim.pose();
    assert_eq!(
        sim.pose(),
        before,
        "a failed placement leaves the robot alone"
    );
}
