//! `khepera arenas`: the built-in arenas.

use khepera_sim::Arena;

use crate::output;

/// Lists every built-in arena with its size, obstacles and start poses.
pub fn execute() -> anyhow::Result<()> {
    let mut text = format!(
        "{:<12} {:>16} {:>10} {:>7}\n",
        "arena", "extent (mm)", "obstacles", "starts"
    );
    for name in Arena::BUILTIN {
        let arena = Arena::resolve(name)?;
        let (mut w, mut h) = (0.0f32, 0.0f32);
        for p in &arena.walls {
            w = w.max(p[0]);
            h = h.max(p[1]);
        }
        text += &format!(
            "{:<12} {:>16} {:>10} {:>7}\n",
            name,
            format!("{w:.0} × {h:.0}"),
            arena.obstacles.len(),
            arena.starts.len()
        );
    }
    text += "\nUse a name with --arena, or give the path of your own arena TOML file.";
    output::print(&text)?;
    Ok(())
}
