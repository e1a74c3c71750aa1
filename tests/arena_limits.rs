//! Arenas at and beyond the size limits: the largest accepted arena validates, one point,
//! obstacle or millimetre more is refused with the limit named, and arena files that are not
//! regular files or are too large are refused before being read.

use khepera_sim::limits::{MAX_OBSTACLES, MAX_POLYGON_POINTS, MAX_STARTS};
use khepera_sim::{Arena, SimConfig};

fn parse(text: &str) -> Result<Arena, String> {
    Arena::from_toml(text, "large.toml", "large").map_err(|e| e.to_string())
}

/// The error of resolving the arena file at `path`.
fn resolve_err(path: &str) -> String {
    Arena::resolve(path).unwrap_err().to_string()
}

/// Checks that `text` is refused with an error containing `message`.
fn assert_refused(text: &str, message: &str) {
    let err = parse(text).unwrap_err();
    assert!(err.contains(message), "{err}");
}

#[test]
fn the_largest_arena_is_valid() {
    let arena = parse(&khepera_rl::large_arena_toml()).unwrap();
    assert_eq!(arena.walls.len(), MAX_POLYGON_POINTS);
    assert_eq!(arena.obstacles.len(), MAX_OBSTACLES);
    assert_eq!(arena.starts.len(), MAX_STARTS);
    arena.validate(&SimConfig::default().body).unwrap();
}

#[test]
fn one_more_wall_point_is_refused() {
    let text = khepera_rl::large_arena_toml().replacen("points = [", "points = [[50000, 9000],", 1);
    assert_refused(&text, "walls: 10001 points, more than the limit of 10000");
}

#[test]
fn one_more_obstacle_is_refused() {
    let text = khepera_rl::large_arena_toml()
        + "[[cylinder]]\ncenter = [50000.0, 50000.0]\nradius = 1.0\n";
    assert_refused(
        &text,
        "obstacles: 10001 obstacles, more than the limit of 10000",
    );
}

#[test]
fn a_self_crossing_large_wall_is_found() {
    // Two far-apart points swapped: their four edges cross the polygon.
    let text = khepera_rl::large_arena_toml();
    let arena = parse(&text).unwrap();
    let mut walls = arena.walls.clone();
    walls.swap(10, 5_000);
    let bad = Arena { walls, ..arena };
    let err = bad
        .validate(&SimConfig::default().body)
        .unwrap_err()
        .to_string();
    assert!(err.contains("no crossing edges"), "{err}");
}

#[test]
fn a_huge_size_is_named_as_written_with_its_line() {
    let text = "[walls]\nsize = [1e300, 1e300]\n[[start]]\nx = 1\ny = 1\n";
    let err = parse(text).unwrap_err();
    assert!(
        err.starts_with("large.toml:2: 1e300 mm is out of range"),
        "{err}"
    );
    assert!(err.contains("±100000 mm"), "{err}");
}

#[test]
fn dev_zero_and_a_fifo_are_refused_without_reading() {
    let err = resolve_err("/dev/zero");
    assert_eq!(err, "/dev/zero: is a character device, not a regular file");
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("arena.toml");
    let status = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(status.success());
    let err = resolve_err(fifo.to_str().unwrap());
    assert!(
        err.ends_with("is a FIFO (named pipe), not a regular file"),
        "{err}"
    );
}

#[test]
fn an_arena_file_over_the_limit_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("big.toml");
    let mut text = khepera_rl::large_arena_toml();
    while text.len() <= 4 << 20 {
        text.push_str("# padding padding padding padding padding padding padding padding\n");
    }
    std::fs::write(&path, text).unwrap();
    let err = resolve_err(path.to_str().unwrap());
    assert!(
        err.contains("larger than the 4 MiB limit for an arena file"),
        "{err}"
    );
}
