//! The quick starts compile as written when pasted into a new crate with the
//! `[dependencies]` their README shows: the README doctests (`src/lib.rs`, and each crate's
//! own) compile and run them against the workspace, and this checks that every crate they
//! name is one of the dependencies they list (the workspace has more: a snippet using
//! `hull_core` under a `[dependencies]` of hull-rapier alone would compile here, and not in
//! the user's crate).

use std::collections::BTreeSet;

/// Each `toml` block's dependency names (as Rust crate names), paired with the `rust` blocks
/// that follow it up to the next `toml` block.
fn quick_starts(readme: &str) -> Vec<(BTreeSet<String>, Vec<String>)> {
    let mut out: Vec<(BTreeSet<String>, Vec<String>)> = Vec::new();
    let mut rest = readme;
    while let Some(start) = rest.find("```") {
        let after = &rest[start + 3..];
        let (lang, body) = after.split_once('\n').unwrap_or((after, ""));
        let end = body.find("```").unwrap_or(body.len());
        let code = &body[..end];
        match lang.trim() {
            "toml" => {
                let deps = code
                    .lines()
                    .filter_map(|l| l.split_once('=').map(|(name, _)| name.trim().replace('-', "_")))
                    .filter(|name| !name.is_empty() && !name.starts_with('['))
                    .collect();
                out.push((deps, Vec::new()));
            }
            l if l.starts_with("rust") => {
                if let Some(last) = out.last_mut() {
                    last.1.push(code.to_string());
                }
            }
            _ => {}
        }
        rest = &body[(end + 3).min(body.len())..];
    }
    out
}

/// The crates a snippet names: the roots of its `use` paths and of `name::` paths that do
/// not follow another path segment, a `.` (a method's turbofish) or a name the snippet
/// imported (`shapes::cuboid` after `use hull_core::shapes`).
fn crates_named(code: &str) -> BTreeSet<String> {
    let mut imported = BTreeSet::new();
    for line in code.lines().map(|l| l.trim_start_matches('#').trim()).filter(|l| l.starts_with("use ")) {
        let tail = line.trim_end_matches(';');
        let names = match tail.rsplit_once("::") {
            Some((_, last)) => last.trim_matches(|c| c == '{' || c == '}').to_string(),
            None => String::new(),
        };
        imported.extend(names.split(',').map(|n| n.trim().to_string()).filter(|n| !n.is_empty()));
    }
    let mut named = BTreeSet::new();
    for line in code.lines() {
        let line = line.trim_start_matches('#').trim();
        let mut chars = line.char_indices().peekable();
        while let Some((i, c)) = chars.next() {
            let starts = (c.is_ascii_lowercase() || c == '_')
                && line[..i].chars().next_back().is_none_or(|p| !(p.is_alphanumeric() || "_:.".contains(p)));
            if !starts {
                continue;
            }
            let word: String = line[i..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            if line[i + word.len()..].starts_with("::") && !imported.contains(&word) {
                named.insert(word.clone());
            }
            for _ in 1..word.len() {
                chars.next();
            }
        }
    }
    named
}

const LANGUAGE: &[&str] = &["std", "core", "alloc", "crate", "self", "super"];

#[test]
fn quick_starts_name_only_their_dependencies() {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut checked = 0;
    for path in
        ["README.md", "crates/hull-core/README.md", "crates/hull-rapier/README.md", "crates/hull-bevy/README.md"]
    {
        let readme = std::fs::read_to_string(format!("{root}/{path}")).unwrap();
        for (deps, snippets) in quick_starts(&readme) {
            for code in snippets {
                for name in crates_named(&code) {
                    assert!(
                        deps.contains(&name) || LANGUAGE.contains(&name.as_str()),
                        "{path}: a quick start names `{name}`, which its [dependencies] ({deps:?}) do not list:\n{code}"
                    );
                }
                checked += 1;
            }
        }
    }
    assert!(checked >= 4, "only {checked} snippets found");
}

#[test]
fn the_check_catches_an_undeclared_crate() {
    let readme = "```toml\n[dependencies]\nhull-rapier = \"0.1\"\n```\n\n```rust\nuse hull_core::Scratch;\nlet x = hull_rapier::hull_core::ForceKind::Air;\n```\n";
    let (deps, snippets) = quick_starts(readme).remove(0);
    assert_eq!(deps, BTreeSet::from(["hull_rapier".to_string()]));
    assert_eq!(crates_named(&snippets[0]), BTreeSet::from(["hull_core".to_string(), "hull_rapier".to_string()]));
}
