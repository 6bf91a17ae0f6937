//! ARCHITECTURE.md is the code's true map: every `use` path in `src/` goes
//! down the layers its table lists, the files of each module import each
//! other without a cycle, the functions its diagrams name exist, and no
//! function is longer than two screens except the flat tables.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const LONGEST_FUNCTION: usize = 120;
/// Functions that are flat tables (one row a line of output), exempt from the length rule.
const FLAT_TABLES: [&str; 2] = ["table1", "summary_table"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `.rs` file under `src/`, with its text.
fn sources() -> Vec<(PathBuf, String)> {
    fn walk(dir: &Path, out: &mut Vec<(PathBuf, String)>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .expect("src is readable")
            .flatten()
            .map(|e| e.path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&p).expect("a source file");
                out.push((p, text));
            }
        }
    }
    let mut out = Vec::new();
    walk(&root().join("src"), &mut out);
    out
}

/// The code of a file without comments (doc links are not imports).
fn code(text: &str) -> String {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// `src/planner/gtvp.rs` -> ["planner", "gtvp"]; `src/planner/mod.rs` -> ["planner"].
fn module_path(path: &Path) -> Vec<String> {
    let rel = path.strip_prefix(root().join("src")).expect("under src");
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.last().is_some_and(|p| p == "mod" || p == "lib") {
        parts.pop();
    }
    parts
}

/// The top-level modules each path in `code` names: `crate::x::...` and
/// (from a file at `module`) `super::x`, resolved to absolute paths.
fn references(code: &str, module: &[String]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let ident = |s: &str| -> Vec<String> {
        s.split("::")
            .map(|p| {
                p.chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect::<String>()
            })
            .take_while(|p| !p.is_empty())
            .collect()
    };
    for (i, _) in code.match_indices("crate::") {
        let path = ident(&code[i + "crate::".len()..]);
        if !path.is_empty() {
            out.push(path);
        }
    }
    for (i, _) in code.match_indices("super::") {
        // `super::super::` is read once, from its first `super`.
        if code[..i].ends_with("super::") {
            continue;
        }
        let mut rest = &code[i..];
        // A file's `super` is its module's parent; `mod.rs` is the module itself.
        let mut base: Vec<String> = module.to_vec();
        while let Some(r) = rest.strip_prefix("super::") {
            base.pop();
            rest = r;
        }
        let mut path = base;
        path.extend(ident(rest));
        out.push(path);
    }
    out
}

/// The layers of ARCHITECTURE.md's table: module name -> layer number.
fn layers() -> BTreeMap<String, usize> {
    let doc = std::fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    let mut out = BTreeMap::new();
    for line in doc.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() < 4 {
            continue;
        }
        let Ok(layer) = cells[1].parse::<usize>() else {
            continue;
        };
        for m in cells[2].split(',') {
            let m = m.trim().trim_matches('`').trim_end_matches(".rs");
            out.insert(m.to_string(), layer);
        }
    }
    out
}

#[test]
fn every_arrow_goes_down_the_layers_of_architecture_md() {
    let layers = layers();
    assert!(
        layers.len() >= 10,
        "the layer table lists too few modules: {layers:?}"
    );
    let mut wrong = BTreeSet::new();
    for (path, text) in sources() {
        let module = module_path(&path);
        let Some(top) = module.first().cloned() else {
            continue; // lib.rs declares the modules
        };
        let top = if top == "main" {
            "main".to_string()
        } else {
            top
        };
        let Some(&own) = layers.get(&top) else {
            panic!(
                "{}: module `{top}` is not in ARCHITECTURE.md's table",
                path.display()
            );
        };
        let code = code(&text);
        for r in references(&code, &module) {
            let Some(target) = r.first() else { continue };
            // Macros exported at the crate root (`crate::from_str_by_name!`) live in `named`.
            let target = if target == "from_str_by_name" {
                "named"
            } else {
                target.as_str()
            };
            // `super::Item` from an inline `mod tests` names the file's own items.
            if target == top || target.chars().next().is_some_and(char::is_uppercase) {
                continue;
            }
            match layers.get(target) {
                Some(&l) if l < own => {}
                Some(&l) => {
                    wrong.insert(format!(
                        "{} (layer {own}) uses `{target}` (layer {l})",
                        path.display()
                    ));
                }
                None => {
                    wrong.insert(format!(
                        "{} uses `{target}`, not in the table",
                        path.display()
                    ));
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "arrows against the layers:\n{}",
        wrong.into_iter().collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn the_files_of_each_module_import_each_other_without_a_cycle() {
    // Edges between sibling files: planner/gtvp -> planner/bezier, ...
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (path, text) in sources() {
        let module = module_path(&path);
        if module.len() < 2 {
            continue;
        }
        let from = module[..2].join("/");
        for r in references(&code(&text), &module) {
            if r.len() >= 2 && r[0] == module[0] && r[1] != module[1] {
                edges
                    .entry(from.clone())
                    .or_default()
                    .insert(format!("{}/{}", r[0], r[1]));
            }
        }
    }
    // Depth-first search for a back edge.
    fn visit(
        n: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match state.get(n) {
            Some(1) => {
                let at = stack.iter().position(|s| s == n).unwrap_or(0);
                let mut cycle = stack[at..].to_vec();
                cycle.push(n.to_string());
                return Some(cycle);
            }
            Some(_) => return None,
            None => {}
        }
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for m in edges.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, edges, state, stack) {
                return Some(c);
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in edges.keys() {
        let mut stack = Vec::new();
        if let Some(cycle) = visit(n, &edges, &mut state, &mut stack) {
            panic!("import cycle: {}", cycle.join(" -> "));
        }
    }
    assert!(
        edges.get("planner/interface").is_none_or(|e| !e
            .iter()
            .any(|t| t == "planner/gtvp" || t == "planner/baseline")),
        "the trait's file builds no planner"
    );
}

#[test]
fn the_functions_architecture_md_names_exist() {
    let doc = std::fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    let all: String = sources().into_iter().map(|(_, t)| t).collect();
    let defined = |name: &str| {
        [
            "fn ",
            "struct ",
            "enum ",
            "trait ",
            "const ",
            "mod ",
            "type ",
            "macro_rules! ",
        ]
        .iter()
        .any(|k| all.contains(&format!("{k}{name}")))
            || all.contains(&format!("    {name}: "))
            || all.contains(&format!("pub {name}: "))
    };
    let mut missing = BTreeSet::new();
    // Every `Type::item` and every `name` in code spans and diagrams that looks like code.
    let mut in_block = false;
    for line in doc.lines() {
        if line.starts_with("```") {
            in_block = !in_block;
            continue;
        }
        let spans: Vec<&str> = if in_block {
            line.split(|c: char| c.is_whitespace() || "(),:;|<>=".contains(c))
                .filter(|w| !w.is_empty())
                .collect()
        } else {
            line.split('`').skip(1).step_by(2).collect()
        };
        for span in spans {
            for part in span.split("::") {
                let part = part.trim_end_matches("()").trim_end_matches('!');
                if looks_like_code(part) && !defined(part) {
                    missing.insert(part.to_string());
                }
            }
        }
    }
    // Words of the diagrams that are not code.
    for word in [
        "x_left",
        "x_right",
        "x_start",
        "x_end",
        "d_start",
        "d_end",
        "Judge_Side",
        "Extract",
        "Amplify",
        "Box",
        "Bezier",
        "B-spline",
        "RRT",
        "GTVP",
        "Figure",
        "Table",
        "TOML",
        "README",
        "Rerun",
        "CLI",
    ] {
        missing.remove(word);
    }
    assert!(
        missing.is_empty(),
        "ARCHITECTURE.md names what src/ does not define: {missing:?}"
    );
}

#[test]
fn no_function_is_longer_than_two_screens_except_flat_tables() {
    let mut long = Vec::new();
    for (path, text) in sources() {
        let lines: Vec<&str> = text.lines().collect();
        let mut i = 0;
        while i < lines.len() {
            let l = lines[i].trim_start();
            let l = l
                .strip_prefix("pub(crate) ")
                .or_else(|| l.strip_prefix("pub(super) "))
                .or_else(|| l.strip_prefix("pub "))
                .unwrap_or(l);
            let l = l.strip_prefix("const ").unwrap_or(l);
            if let Some(rest) = l.strip_prefix("fn ") {
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                // Count lines to the brace that closes the body.
                let (mut depth, mut started, mut j) = (0i32, false, i);
                while j < lines.len() {
                    let line = code(lines[j]);
                    let line = strip_literals(&line);
                    for ch in line.chars() {
                        match ch {
                            '{' => {
                                depth += 1;
                                started = true;
                            }
                            '}' => depth -= 1,
                            _ => {}
                        }
                    }
                    if (started && depth == 0) || (!started && line.contains(';')) {
                        break;
                    }
                    j += 1;
                }
                let length = j - i + 1;
                if started && length > LONGEST_FUNCTION && !FLAT_TABLES.contains(&name.as_str()) {
                    long.push(format!(
                        "{}:{} `{name}` has {length} lines",
                        path.display(),
                        i + 1
                    ));
                }
            }
            i += 1;
        }
    }
    assert!(
        long.is_empty(),
        "functions over {LONGEST_FUNCTION} lines:\n{}",
        long.join("\n")
    );
}

/// A word of ARCHITECTURE.md that names code: snake_case (with an
/// underscore) or CamelCase, letters, digits and underscores only, and not
/// a CONSTANT (constants are quoted with their module, and checked by use).
fn looks_like_code(word: &str) -> bool {
    let identifier = !word.is_empty() && word.chars().all(|c| c.is_alphanumeric() || c == '_');
    let constant = word
        .chars()
        .all(|c| c.is_uppercase() || c == '_' || c.is_ascii_digit());
    let snake = word.contains('_');
    let camel = word.chars().next().is_some_and(char::is_uppercase)
        && word.chars().skip(1).any(char::is_lowercase);
    identifier && !constant && (snake || camel)
}

/// A line without its string and character literals (braces in them are not code).
fn strip_literals(line: &str) -> String {
    let mut out = String::new();
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '"' {
            while let Some(d) = chars.next() {
                if d == '\\' {
                    chars.next();
                } else if d == '"' {
                    break;
                }
            }
        } else if c == '\'' {
            // A char literal ('{', '\n') or a lifetime ('a): skip only a literal.
            let rest: String = chars.clone().take(3).collect();
            if rest.starts_with('\\') || rest.chars().nth(1) == Some('\'') {
                while let Some(d) = chars.next() {
                    if d == '\\' {
                        chars.next();
                    } else if d == '\'' {
                        break;
                    }
                }
            }
        } else {
            out.push(c);
        }
    }
    out
}
