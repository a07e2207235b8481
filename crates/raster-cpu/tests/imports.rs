//! raster-cpu's source files stand in layers: no file imports, directly or through others, a
//! file that imports it.
//!
//! The test reads every `.rs` file under `src/` and takes as an edge from file F to file G every
//! path in F that names G's module: each `crate::…` and `super::…` path (in `use` lines, inline
//! in code, in doc links and comments alike; the items of `crate::{…}` groups one by one), and
//! each `mod child;` declaration (a parent stands above its children, so a child that names its
//! parent's items is a circle). A path names the deepest module file it reaches: `crate::a::b::C`
//! names `a/b.rs` (or `a/b/mod.rs`) when that file exists, else `a.rs`, else the crate root.
//! Then it looks for a circle in that graph and prints one if there is.
//!
//! What it cannot catch: paths written without `crate::` or `super::` (a `use` of a child
//! module's item through the child's plain name is taken as the declaration edge only), and
//! macros that build paths from fragments.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The module path of a source file under `src/` (`lib.rs`: empty; `a/mod.rs`: `[a]`).
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap_or(file);
    let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    let last = parts.pop().unwrap_or_default();
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" && stem != "lib" {
        parts.push(stem.to_string());
    }
    parts
}

/// Every `.rs` file under `dir`.
fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The identifiers of a path that starts at `text[0]` (`a::b::{c, d::e}` gives `[[a, b, c],
/// [a, b, d, e]]`; a group's items are taken one level deep, which is all the tree uses).
fn paths_at(text: &str) -> Vec<Vec<String>> {
    let ident = |s: &str| -> (String, usize) {
        let n = s.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(s.len());
        (s[..n].to_string(), n)
    };
    let mut head = Vec::new();
    let mut rest = text;
    loop {
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            return group[..end]
                .split(',')
                .map(|item| {
                    let mut p = head.clone();
                    p.extend(item.trim().split("::").map(|s| ident(s.trim()).0).filter(|s| !s.is_empty()));
                    p
                })
                .collect();
        }
        let (id, n) = ident(rest);
        if id.is_empty() {
            break;
        }
        head.push(id);
        rest = &rest[n..];
        match rest.strip_prefix("::") {
            Some(r) => rest = r,
            None => break,
        }
    }
    vec![head]
}

/// The inline modules of a file (`mod name { … }`) as (start, end, name) byte ranges, by
/// matching braces (braces in strings and comments are rare enough in this tree to count).
fn inline_modules(text: &str) -> Vec<(usize, usize, String)> {
    let mut open: Vec<(usize, Option<String>)> = Vec::new();
    let mut out = Vec::new();
    for (i, c) in text.char_indices() {
        match c {
            '{' => {
                let before = text[..i].trim_end();
                let name = before
                    .rsplit_once(|c: char| c.is_whitespace())
                    .filter(|(head, _)| head.trim_end().ends_with("mod"))
                    .map(|(_, n)| n.to_string());
                open.push((i, name));
            }
            '}' => {
                if let Some((start, Some(name))) = open.pop() {
                    out.push((start, i, name));
                }
            }
            _ => {}
        }
    }
    out
}

/// The module file a path from module `from` names, as a module path that has a file.
fn resolve(modules: &BTreeSet<Vec<String>>, from: &[String], path: &[String]) -> Option<Vec<String>> {
    let (mut base, rest): (Vec<String>, &[String]) = match path.first().map(String::as_str) {
        Some("crate") => (Vec::new(), &path[1..]),
        Some("super") => {
            let mut b = from.to_vec();
            let mut r = path;
            while r.first().map(String::as_str) == Some("super") {
                b.pop();
                r = &r[1..];
            }
            (b, r)
        }
        _ => return None,
    };
    for seg in rest {
        let mut next = base.clone();
        next.push(seg.clone());
        if !modules.contains(&next) {
            break;
        }
        base = next;
    }
    Some(base)
}

/// The import graph of the crate at `src` (module path to the module paths it names).
fn graph(src: &Path) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let mut all = Vec::new();
    files(src, &mut all);
    let modules: BTreeSet<Vec<String>> = all.iter().map(|f| module_of(src, f)).collect();
    let mut g = BTreeMap::new();
    for f in &all {
        let me = module_of(src, f);
        let text = std::fs::read_to_string(f).unwrap_or_default();
        let mut out = BTreeSet::new();
        let inline = inline_modules(&text);
        for (i, _) in text.match_indices("crate::").chain(text.match_indices("super::")) {
            // A whole word only (not `my_crate::`).
            let before = text[..i].chars().next_back();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue;
            }
            // Inside `mod tests { … }`, `super::` is the file's own module.
            let mut at = me.clone();
            at.extend(inline.iter().filter(|(s, e, _)| *s <= i && i < *e).map(|(.., n)| n.clone()));
            for p in paths_at(&text[i..]) {
                if let Some(m) = resolve(&modules, &at, &p) {
                    out.insert(m);
                }
            }
        }
        for line in text.lines() {
            let l = line.trim_start();
            let l = l.strip_prefix("pub(crate) ").or_else(|| l.strip_prefix("pub ")).unwrap_or(l);
            if let Some(name) = l.strip_prefix("mod ").and_then(|r| r.strip_suffix(';')) {
                let mut child = me.clone();
                child.push(name.trim().to_string());
                out.insert(child);
            }
        }
        out.remove(&me);
        g.insert(me, out);
    }
    g
}

/// A circle of the graph, if there is one (depth-first search for a back edge).
fn circle(g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Option<Vec<Vec<String>>> {
    fn visit(
        n: &Vec<String>,
        g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, u8>,
        stack: &mut Vec<Vec<String>>,
    ) -> Option<Vec<Vec<String>>> {
        state.insert(n.clone(), 1);
        stack.push(n.clone());
        for m in g.get(n).into_iter().flatten() {
            match state.get(m).copied().unwrap_or(0) {
                1 => {
                    let at = stack.iter().position(|s| s == m).unwrap_or(0);
                    let mut c = stack[at..].to_vec();
                    c.push(m.clone());
                    return Some(c);
                }
                0 => {
                    if let Some(c) = visit(m, g, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in g.keys() {
        if state.get(n).copied().unwrap_or(0) == 0 {
            let mut stack = Vec::new();
            if let Some(c) = visit(n, g, &mut state, &mut stack) {
                return Some(c);
            }
        }
    }
    None
}

fn name(m: &[String]) -> String {
    if m.is_empty() { "lib".to_string() } else { m.join("/") }
}

#[test]
fn no_source_file_imports_itself_through_others() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let g = graph(&src);
    assert!(g.len() > 10, "read only {} files under {}", g.len(), src.display());
    if let Some(c) = circle(&g) {
        let names: Vec<String> = c.iter().map(|m| name(m)).collect();
        panic!("an import circle among raster-cpu's files: {}", names.join(" -> "));
    }
}

/// The reader itself: a small tree with a circle through a `use` group, a `super::` path and an
/// inline path is found; the same tree without the back edge is not.
#[test]
fn the_reader_finds_circles_of_every_kind_of_path() {
    let dir = std::env::temp_dir().join(format!("kappa-imports-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let src = dir.join("src");
    std::fs::create_dir_all(src.join("a")).unwrap();
    std::fs::write(src.join("lib.rs"), "mod a;\nmod b;\nmod c;\n").unwrap();
    std::fs::write(src.join("a/mod.rs"), "pub(crate) mod x;\n").unwrap();
    std::fs::write(src.join("a/x.rs"), "use crate::{b::B, c};\n").unwrap();
    std::fs::write(src.join("b.rs"), "fn f() { crate::c::g() }\n").unwrap();
    let cases = [
        ("c.rs", "use crate::a::x::X;\n", true),         // c -> a/x -> b -> c
        ("c.rs", "fn g() { crate::a::x::h() }\n", true), // inline
        ("c.rs", "/// See [`crate::a::x`].\n", true),    // a doc link
        ("c.rs", "pub fn g() {}\n", false),
    ];
    for (file, text, want) in cases {
        std::fs::write(src.join(file), text).unwrap();
        assert_eq!(circle(&graph(&src)).is_some(), want, "{text}");
    }
    // `super::` inside the file's own `mod tests { … }` is the file itself: no circle.
    std::fs::write(src.join("c.rs"), "pub fn g() {}\n#[cfg(test)]\nmod tests {\n    use super::*;\n}\n").unwrap();
    assert!(circle(&graph(&src)).is_none());
    // A child naming its parent's item through `super::`: parent -> child -> parent.
    std::fs::write(src.join("a/x.rs"), "use super::Y;\n").unwrap();
    assert!(circle(&graph(&src)).is_some());
    // Naming a sibling through `super::` is no circle.
    std::fs::write(src.join("a/mod.rs"), "pub(crate) mod x;\npub(crate) mod z;\n").unwrap();
    std::fs::write(src.join("a/z.rs"), "pub struct Y;\n").unwrap();
    std::fs::write(src.join("a/x.rs"), "use super::z::Y;\n").unwrap();
    assert!(circle(&graph(&src)).is_none());
    let _ = std::fs::remove_dir_all(&dir);
}
