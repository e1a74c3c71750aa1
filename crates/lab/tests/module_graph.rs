//! The modules of `lab` import one another without a circle, and every item has one import
//! path: a module's settings and errors sit in modules below the loops that use them
//! (ARCHITECTURE.md, "The lab crate"), and this test keeps them there.
//!
//! It reads the sources under `src/`, finds every `crate::`, `super::` and `self::` path in
//! code (comments and string literals are skipped), and builds, for each directory of modules
//! (the crate root, `compare/`, ...), the graph of which sibling module names which. A cycle in
//! any of them fails the test, naming it.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// A module's path from the crate root, e.g. `["compare", "cell"]`.
type ModPath = Vec<String>;

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every source file under `dir` with its module path.
fn modules(dir: &Path, path: &ModPath, out: &mut Vec<(ModPath, PathBuf)>) {
    let mut entries: Vec<_> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for entry in entries {
        let name = entry.file_stem().unwrap().to_str().unwrap().to_owned();
        if entry.is_dir() {
            let mut sub = path.clone();
            sub.push(name);
            modules(&entry, &sub, out);
        } else if entry.extension().is_some_and(|e| e == "rs") {
            let mut module = path.clone();
            if name != "mod" && name != "lib" {
                module.push(name);
            }
            out.push((module, entry));
        }
    }
}

/// The code of `text` with its comments and string and character literals blanked out (each
/// replaced by a space), so that neither a doc link nor a message reads as an import.
fn code_only(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < c.len() {
        let next = c.get(i + 1).copied();
        if c[i] == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && next == Some('*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if c[i] == 'r' && (next == Some('"') || next == Some('#')) && !ident(&c, i) {
            // A raw string: r"..." or r#"..."#.
            let mut j = i + 1;
            let mut hashes = 0;
            while c.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if c.get(j) != Some(&'"') {
                out.push(c[i]);
                i += 1;
                continue;
            }
            j += 1;
            while j < c.len() {
                if c[j] == '"' && (0..hashes).all(|k| c.get(j + 1 + k) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            i = j;
            out.push(' ');
        } else if c[i] == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push(' ');
        } else if c[i] == '\'' && (c.get(i + 2) == Some(&'\'') || next == Some('\\')) {
            // A character literal ('{', '\n'); a lifetime has no closing quote.
            i += 2;
            while i < c.len() && c[i] != '\'' {
                i += 1;
            }
            i += 1;
            out.push(' ');
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// Whether `c[i]` continues an identifier (so an `r` there does not open a raw string).
fn ident(c: &[char], i: usize) -> bool {
    i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_')
}

/// The paths (from the crate root) that `code`, the code of module `module`, names through
/// `crate::`, `super::` or `self::`, each expanded through its use tree (`crate::a::{b, c::d}`
/// names `a::b` and `a::c::d`). Inline modules (`mod tests { ... }`) are followed, so a
/// `super::` inside one is the file's module.
fn named_paths(module: &ModPath, code: &str) -> Vec<ModPath> {
    let tokens = tokenize(code);
    let mut paths = Vec::new();
    // The module each brace depth is in: inline modules push their name.
    let mut scopes: Vec<(usize, ModPath)> = vec![(0, module.clone())];
    let mut depth = 0usize;
    let mut i = 0;
    while i < tokens.len() {
        let here = scopes.last().unwrap().1.clone();
        match tokens[i].as_str() {
            "{" => depth += 1,
            "}" => {
                depth -= 1;
                if scopes.len() > 1 && scopes.last().unwrap().0 == depth {
                    scopes.pop();
                }
            }
            "mod" if tokens.get(i + 2).is_some_and(|t| t == "{") => {
                let mut inner = here.clone();
                inner.push(tokens[i + 1].clone());
                scopes.push((depth, inner));
                depth += 1;
                i += 3;
                continue;
            }
            start @ ("crate" | "super" | "self")
                if tokens.get(i + 1).is_some_and(|t| t == "::")
                    && (i == 0 || tokens[i - 1] != "$" && tokens[i - 1] != "::") =>
            {
                let base = match start {
                    "crate" => Vec::new(),
                    "super" => here[..here.len().saturating_sub(1)].to_vec(),
                    _ => here.clone(),
                };
                i = tree(&tokens, i + 2, base, &mut paths);
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    paths
}

/// Reads the use tree (or plain path) starting at `tokens[i]` under `prefix` into `out`;
/// returns the index after it.
fn tree(tokens: &[String], mut i: usize, mut prefix: ModPath, out: &mut Vec<ModPath>) -> usize {
    loop {
        match tokens.get(i).map(String::as_str) {
            Some("{") => {
                i += 1;
                while tokens.get(i).is_some_and(|t| t != "}") {
                    i = tree(tokens, i, prefix.clone(), out);
                    if tokens.get(i).is_some_and(|t| t == ",") {
                        i += 1;
                    }
                }
                return i + 1;
            }
            Some("super") => {
                prefix.pop();
                i += 1;
            }
            Some(t) if t.chars().all(|c| c.is_alphanumeric() || c == '_') => {
                if t != "self" {
                    prefix.push(t.to_owned());
                }
                i += 1;
            }
            _ => {
                out.push(prefix);
                return i;
            }
        }
        if tokens.get(i).is_some_and(|t| t == "::") {
            i += 1;
        } else {
            out.push(prefix);
            return i;
        }
    }
}

/// Identifiers, `::` and single punctuation characters.
fn tokenize(code: &str) -> Vec<String> {
    let c: Vec<char> = code.chars().collect();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < c.len() {
        if c[i].is_alphanumeric() || c[i] == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            tokens.push(c[start..i].iter().collect());
        } else if c[i] == ':' && c.get(i + 1) == Some(&':') {
            tokens.push("::".into());
            i += 2;
        } else {
            if !c[i].is_whitespace() {
                tokens.push(c[i].to_string());
            }
            i += 1;
        }
    }
    tokens
}

/// For each directory of modules (its path), which sibling names which.
type Graphs = BTreeMap<ModPath, BTreeMap<String, BTreeSet<String>>>;

fn graphs() -> Graphs {
    let mut files = Vec::new();
    modules(&src(), &Vec::new(), &mut files);
    let known: BTreeSet<ModPath> = files.iter().map(|(m, _)| m.clone()).collect();
    let mut graphs = Graphs::new();
    for (module, file) in &files {
        let code = code_only(&fs::read_to_string(file).unwrap());
        for named in named_paths(module, &code) {
            // The first place the two paths part: the siblings there are the edge.
            let common = module
                .iter()
                .zip(&named)
                .take_while(|(a, b)| a == b)
                .count();
            let (Some(from), Some(to)) = (module.get(common), named.get(common)) else {
                continue;
            };
            if known.contains(&named[..=common]) {
                graphs
                    .entry(module[..common].to_vec())
                    .or_default()
                    .entry(from.clone())
                    .or_default()
                    .insert(to.clone());
            }
        }
    }
    graphs
}

/// A cycle of `graph`, if it has one, as the modules along it (the first repeated at the end).
fn cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        done: &mut BTreeSet<String>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        if let Some(at) = stack.iter().position(|n| n == node) {
            let mut found = stack[at..].to_vec();
            found.push(node.to_owned());
            return Some(found);
        }
        if done.contains(node) {
            return None;
        }
        stack.push(node.to_owned());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(found) = visit(next, graph, done, stack) {
                return Some(found);
            }
        }
        stack.pop();
        done.insert(node.to_owned());
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|node| visit(node, graph, &mut done, &mut Vec::new()))
}

#[test]
fn no_two_modules_of_lab_import_each_other_even_through_others() {
    let graphs = graphs();
    let top = &graphs[&Vec::new()];
    // The reading finds the crate's imports at all (it would pass on an empty graph).
    assert!(top["runs"].contains("experiment"), "{top:?}");
    assert!(top["experiment"].contains("learners"), "{top:?}");
    assert!(graphs[&vec!["compare".to_owned()]]["cell"].contains("config"));
    for (dir, graph) in &graphs {
        if let Some(found) = cycle(graph) {
            panic!(
                "the modules of lab/src/{} import one another in a circle: {}",
                dir.join("/"),
                found.join(" -> ")
            );
        }
    }
}

#[test]
fn a_circle_is_found() {
    let code = code_only(
        "use crate::b::X; // crate::c::Y\n\
         fn f() { let s = \"crate::c::Z\"; crate::d::{e, f::g}(); }\n\
         #[cfg(test)]\nmod tests { use super::helper; use super::super::h::I; }",
    );
    let a = vec!["m".to_owned(), "a".to_owned()];
    let named = named_paths(&a, &code);
    let strings: Vec<String> = named.iter().map(|p| p.join("::")).collect();
    assert_eq!(
        strings,
        ["b::X", "d::e", "d::f::g", "m::a::helper", "m::h::I"],
        "comments and strings are not code; super:: in an inline module is the file's module"
    );
    let graph: BTreeMap<String, BTreeSet<String>> = [("a", "b"), ("b", "c"), ("c", "a")]
        .iter()
        .map(|&(f, t)| (f.to_owned(), BTreeSet::from([t.to_owned()])))
        .collect();
    assert_eq!(cycle(&graph).unwrap(), ["a", "b", "c", "a"]);
    let mut open = graph.clone();
    open.remove("c");
    assert_eq!(cycle(&open), None);
}

#[test]
fn every_item_of_lab_has_one_import_path() {
    let lib = code_only(&fs::read_to_string(src().join("lib.rs")).unwrap());
    assert!(
        !lib.contains("pub use"),
        "lib.rs re-exports items that their modules already export"
    );
    // A directory module's facade re-exports from private submodules only.
    let mut files = Vec::new();
    modules(&src(), &Vec::new(), &mut files);
    for (module, file) in files
        .iter()
        .filter(|(m, f)| !m.is_empty() && f.ends_with("mod.rs"))
    {
        let code = code_only(&fs::read_to_string(file).unwrap());
        let tokens = tokenize(&code);
        let public = tokens.windows(2).any(|w| w[0] == "pub" && w[1] == "mod");
        let reexports = tokens.windows(2).any(|w| w[0] == "pub" && w[1] == "use");
        assert!(
            !(public && reexports),
            "lab/src/{}/mod.rs re-exports items of public submodules",
            module.join("/")
        );
    }
}
