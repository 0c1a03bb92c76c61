//! Data flows one way: no module of the library imports one above it in
//! the layer order `ARCHITECTURE.md` documents ("Layers, bottom to top:
//! ..."), checked over every `crate::` path outside comments.

use std::path::Path;

use crate::support::root;

/// The layer order `ARCHITECTURE.md` states on the line starting with
/// `prefix`, bottom first.
fn stated_order(prefix: &str) -> Vec<String> {
    let text = std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap();
    let line = text
        .lines()
        .find_map(|l| l.strip_prefix(prefix))
        .unwrap_or_else(|| panic!("ARCHITECTURE.md states `{prefix}...`"));
    line.split(',')
        .map(|s| s.trim().trim_end_matches('.').to_string())
        .collect()
}

/// The documented layer order, bottom first.
fn layers() -> Vec<String> {
    stated_order("Layers, bottom to top: ")
}

/// The documented order of `output`'s own layers, bottom first.
fn output_layers() -> Vec<String> {
    stated_order("Output's layers, bottom to top: ")
}

/// The top-level module a library file belongs to (`None` for `lib.rs`).
fn module_of(rel: &Path) -> Option<String> {
    let mut parts = rel.iter();
    let first = parts.next()?.to_string_lossy().into_owned();
    if parts.next().is_some() {
        Some(first)
    } else {
        first
            .strip_suffix(".rs")
            .filter(|m| *m != "lib")
            .map(String::from)
    }
}

/// `text` with comments blanked (line comments; the line structure kept).
fn code_of(text: &str) -> String {
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

fn ident(s: &str) -> String {
    s.chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect()
}

/// The modules named right after `prefix` in `code` (also inside grouped,
/// nested and multi-line `prefix{...}` imports: the names at the group's
/// top level), with their lines.
fn named_after(code: &str, prefix: &str) -> Vec<(usize, String)> {
    let line_of = |at: usize| code[..at].matches('\n').count() + 1;
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = code[from..].find(prefix) {
        let at = from + i;
        let rest = &code[at + prefix.len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 0;
            let mut item_start = true;
            for (k, ch) in group.char_indices() {
                match ch {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => item_start = true,
                    c if item_start && (c.is_ascii_alphanumeric() || c == '_') => {
                        out.push((line_of(at), ident(&group[k..])));
                        item_start = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.push((line_of(at), ident(rest)));
        }
        from = at + prefix.len();
    }
    out
}

/// The names after `super::` chains in `code` that climb at least `ups`
/// modules (exactly `ups` when `exact`), with their lines.
fn named_after_supers(code: &str, ups: usize, exact: bool) -> Vec<(usize, String)> {
    let line_of = |at: usize| code[..at].matches('\n').count() + 1;
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = code[from..].find("super::") {
        let at = from + i;
        let before = code[..at].chars().next_back();
        if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == ':') {
            from = at + 1;
            continue;
        }
        let mut rest = &code[at..];
        let mut n = 0;
        while let Some(r) = rest.strip_prefix("super::") {
            n += 1;
            rest = r;
        }
        if n == ups || (!exact && n > ups) {
            let name = ident(rest);
            if !name.is_empty() {
                out.push((line_of(at), name));
            }
        }
        from = at + n * "super::".len();
    }
    out
}

/// The top-level modules named by the paths in `text` of a file whose
/// module path is `here` (such as `["plan", "walk"]` for
/// `plan/walk/pilot.rs`): `crate::m` (also inside grouped, nested and
/// multi-line `crate::{...}` imports) and `super::` paths that climb to the
/// crate root (flagged: inside an inline `mod tests` a chain climbs one
/// module less, so such a name may be a local item). With their lines.
fn imports(text: &str, here: &[String]) -> Vec<(usize, String, bool)> {
    let code = code_of(text);
    let mut out: Vec<_> = named_after(&code, "crate::")
        .into_iter()
        .map(|(l, m)| (l, m, false))
        .collect();
    out.extend(
        named_after_supers(&code, here.len().max(1), false)
            .into_iter()
            .map(|(l, m)| (l, m, true)),
    );
    out
}

/// The module path of a library file: `plan/walk/pilot.rs` is
/// `plan::walk::pilot`, `plan/mod.rs` is `plan`, `metrics.rs` is `metrics`.
fn module_path(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    if let Some(last) = parts.pop() {
        let stem = last.trim_end_matches(".rs").to_string();
        if stem != "mod" {
            parts.push(stem);
        }
    }
    parts
}

/// Every `file:line: a -> b` that imports upward (or names an unknown
/// module).
fn violations(files: &[(String, String)], order: &[String]) -> Vec<String> {
    let rank = |m: &str| order.iter().position(|l| l == m);
    let mut found = Vec::new();
    for (rel, text) in files {
        let Some(module) = module_of(Path::new(rel)) else {
            continue;
        };
        let Some(mine) = rank(&module) else {
            found.push(format!("{rel}: module `{module}` is in no layer"));
            continue;
        };
        for (line, target, via_super) in imports(text, &module_path(Path::new(rel))) {
            match rank(&target) {
                None if via_super => {}
                Some(r) if r <= mine => {}
                Some(_) => found.push(format!("{rel}:{line}: {module} -> {target} (upward)")),
                None => found.push(format!("{rel}:{line}: {module} -> {target} (no layer)")),
            }
        }
    }
    found
}

/// The layer of `output` a file path names: the folder or file under
/// `output/` (`None` for `output/mod.rs`, the facade, and files outside).
fn output_layer_of(rel: &str) -> Option<String> {
    let rest = rel.strip_prefix("output/")?;
    let first = rest.split('/').next()?;
    let layer = first.strip_suffix(".rs").unwrap_or(first);
    (layer != "mod").then(|| layer.to_string())
}

/// The `output` layers named by the paths in `text` of a file whose
/// module path is `here`: `crate::output::m` (also grouped
/// `crate::output::{a, b}`) and `super::` chains that climb to `output` (a
/// file at depth d, `output/a.rs` 2 and `output/a/b.rs` 3, reaches it with
/// d - 1 supers).
fn output_imports(text: &str, here: &[String]) -> Vec<(usize, String)> {
    let code = code_of(text);
    let mut out = named_after(&code, "crate::output::");
    if here.len() >= 2 {
        out.extend(named_after_supers(&code, here.len() - 1, true));
    }
    out
}

/// Every `file:line: a -> b` inside `output` that imports a layer above
/// its own, or names something of `output` not in a layer (an item
/// re-exported by the facade, reached around the layers).
fn output_violations(files: &[(String, String)], order: &[String]) -> Vec<String> {
    let rank = |m: &str| order.iter().position(|l| l == m);
    let mut found = Vec::new();
    for (rel, text) in files {
        let Some(layer) = output_layer_of(rel) else {
            continue;
        };
        let Some(mine) = rank(&layer) else {
            found.push(format!("{rel}: `output::{layer}` is in no layer"));
            continue;
        };
        for (line, target) in output_imports(text, &module_path(Path::new(rel))) {
            match rank(&target) {
                Some(r) if r <= mine => {}
                Some(_) => found.push(format!("{rel}:{line}: {layer} -> {target} (upward)")),
                None => found.push(format!(
                    "{rel}:{line}: {layer} -> output::{target} (not a layer: name its layer)"
                )),
            }
        }
    }
    found
}

fn library_files() -> Vec<(String, String)> {
    let src = root().join("src");
    let mut out = Vec::new();
    let mut stack = vec![src.clone()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            let rel = p
                .strip_prefix(&src)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            if rel == "bin" {
                continue;
            }
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e == "rs") {
                out.push((rel, std::fs::read_to_string(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn layers_no_module_imports_one_above_it() {
    let order = layers();
    assert!(order.len() >= 10, "{order:?}");
    let files = library_files();
    assert!(files.len() > 40, "{} files", files.len());
    let found = violations(&files, &order);
    assert!(
        found.is_empty(),
        "imports against the layers:\n{}",
        found.join("\n")
    );
}

#[test]
fn layers_output_keeps_its_inner_order() {
    let order = output_layers();
    assert_eq!(
        order,
        [
            "write", "rows", "figures", "draw", "bundles", "readback", "page", "text", "sweep"
        ]
    );
    let files = library_files();
    let mut layers_seen: Vec<String> = files
        .iter()
        .filter_map(|(rel, _)| output_layer_of(rel))
        .collect();
    layers_seen.sort();
    layers_seen.dedup();
    let mut stated = order.clone();
    stated.sort();
    assert_eq!(
        layers_seen, stated,
        "every file of output is in a stated layer"
    );
    let found = output_violations(&files, &order);
    assert!(
        found.is_empty(),
        "imports against output's layers:\n{}",
        found.join("\n")
    );
}

#[test]
fn layers_the_output_check_sees_an_upward_import() {
    let order: Vec<String> = ["write", "rows", "draw"].map(String::from).into();
    let files = vec![
        (
            "output/rows/plan.rs".to_string(),
            "use crate::output::draw::plot;\nuse crate::output::write::Outputs;\n".to_string(),
        ),
        (
            "output/draw/mod.rs".to_string(),
            "use crate::output::{rows::MapRow, Outputs};\n".to_string(),
        ),
        (
            "output/rows/map.rs".to_string(),
            "use super::super::draw::X;\nuse super::plan::Y;\n".to_string(),
        ),
        (
            "output/mod.rs".to_string(),
            "pub use self::draw::X;\n".to_string(),
        ),
        (
            "output/write.rs".to_string(),
            "// crate::output::draw\n".to_string(),
        ),
    ];
    assert_eq!(
        output_violations(&files, &order),
        [
            "output/rows/plan.rs:1: rows -> draw (upward)",
            "output/draw/mod.rs:1: draw -> output::Outputs (not a layer: name its layer)",
            "output/rows/map.rs:1: rows -> draw (upward)",
        ]
    );
}

#[test]
fn layers_the_check_sees_an_upward_import() {
    let order: Vec<String> = ["error", "world", "grid", "sim"].map(String::from).into();
    let files = vec![
        (
            "world/mod.rs".to_string(),
            "use crate::grid::GridParams;\n".to_string(),
        ),
        (
            "grid/mod.rs".to_string(),
            "use crate::{error::Result, world::Point2};\n// crate::sim::X in a comment\n"
                .to_string(),
        ),
        (
            "sim/x.rs".to_string(),
            "let p = crate::world::Point2::new(0.0, 0.0);\n".to_string(),
        ),
        ("lib.rs".to_string(), "pub mod sim;\n".to_string()),
    ];
    assert_eq!(
        violations(&files, &order),
        ["world/mod.rs:1: world -> grid (upward)"]
    );
    let grouped = vec![(
        "world/a.rs".to_string(),
        "use crate::{error::Result, sim::Body};\n".to_string(),
    )];
    assert_eq!(
        violations(&grouped, &order),
        ["world/a.rs:1: world -> sim (upward)"]
    );
    // A group over several lines, with a nested group before the item.
    let multi = vec![(
        "world/b.rs".to_string(),
        "use crate::{
    error::{Error, Result},
    sim::Body,
};
"
        .to_string(),
    )];
    assert_eq!(
        violations(&multi, &order),
        ["world/b.rs:1: world -> sim (upward)"]
    );
    // super:: climbing to the crate root from a module's files.
    let climb = vec![
        (
            "grid/mod.rs".to_string(),
            "use super::sim::Body;
"
            .to_string(),
        ),
        (
            "grid/raster.rs".to_string(),
            "use super::Cell;
use super::super::sim::X;
"
            .to_string(),
        ),
    ];
    assert_eq!(
        violations(&climb, &order),
        [
            "grid/mod.rs:1: grid -> sim (upward)",
            "grid/raster.rs:2: grid -> sim (upward)"
        ]
    );
}
