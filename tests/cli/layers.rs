//! The layering README's architecture map states: each module imports only modules of its
//! own stage or an earlier one. This test reads every `crate::` path in src/ (outside
//! `#[cfg(test)]` modules) and fails on an import that goes up the pipeline, unless it is
//! one of the named exceptions below.

use std::path::Path;

use crate::support::repo;

/// Stages, earliest first (the longest matching prefix decides). `engine/setup/args` is the
/// one argument parser that regions, fixes and pair styles share, so it sits below them.
const STAGES: &[(&str, u32)] = &[
    ("diag", 0),
    ("registry", 0),
    ("io", 1),
    ("script", 2),
    ("engine/state", 3),
    ("engine/setup/args", 3),
    // the semantics table of each LAMMPS release (-lammps), read by every stage
    ("engine/version", 3),
    ("engine/geometry", 4),
    ("engine/setup", 5),
    ("engine/physics", 6),
    ("engine/compute", 7),
    ("engine/output", 8),
    ("engine/eval", 8),
    ("engine/guards", 8),
    ("engine/run", 9),
    ("engine", 9),
    ("emit", 10),
    ("verify", 10),
    ("plot", 10),
    ("cli", 11),
    ("lib", 12),
    ("main", 12),
];

/// Imports that go up, each with the reason it stays (issue #15 left them).
const EXCEPTIONS: &[(&str, &str, &str)] = &[
    (
        "engine/",
        "engine",
        "command handlers are `impl Engine` blocks beside their style (setup, compute, output)",
    ),
    (
        "registry",
        "",
        "the registry joins the rows every style module declares beside its code",
    ),
    (
        "engine/state/world",
        "engine/geometry",
        "the world keeps a copy of the regions for fix wall/gran/region",
    ),
    (
        "engine/setup/change_box",
        "engine/physics",
        "change_box remaps atoms with the periodic wrap physics owns",
    ),
    (
        "engine/setup/fixvars",
        "engine/physics",
        "variables that fixes read are fed into the physics between steps",
    ),
    (
        "engine/setup/settings",
        "engine/compute",
        "thermo_modify temp/press name computes",
    ),
];

fn stage(module: &str) -> Option<(&'static str, u32)> {
    STAGES
        .iter()
        .filter(|(p, _)| module == *p || module.starts_with(&format!("{p}/")))
        .max_by_key(|(p, _)| p.len())
        .copied()
}

/// Does exception `e` (from-module prefix, to-stage or "" for any) allow `from` → `to`?
fn excused_by(e: &(&str, &str, &str), from: &str, to: &str) -> bool {
    let (f, t, _) = *e;
    let from_ok = from == f
        || (f.ends_with('/') && from.starts_with(f))
        || from.starts_with(&format!("{f}/"));
    from_ok && (t.is_empty() || to == t)
}

fn excused(from: &str, to: &str) -> bool {
    EXCEPTIONS.iter().any(|e| excused_by(e, from, to))
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).expect("src dir").flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The `crate::a::b::c` paths of a source text, outside its test module.
fn crate_paths(text: &str) -> Vec<String> {
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
    let mut out = Vec::new();
    for (i, _) in code.match_indices("crate::") {
        let rest = &code[i + "crate::".len()..];
        let path: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
            .collect();
        out.push(path.trim_end_matches(':').replace("::", "/"));
    }
    out
}

#[test]
fn no_module_imports_a_later_stage_of_the_pipeline() {
    let src = repo().join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut upward = Vec::new();
    let mut used = vec![false; EXCEPTIONS.len()];
    for f in &files {
        let rel = f
            .strip_prefix(&src)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let module = rel
            .trim_end_matches(".rs")
            .trim_end_matches("/mod")
            .to_string();
        let Some((_, from_rank)) = stage(&module) else {
            continue;
        };
        let text = std::fs::read_to_string(f).unwrap();
        for path in crate_paths(&text) {
            let Some((to, to_rank)) = stage(&path) else {
                continue;
            };
            if to_rank <= from_rank {
                continue;
            }
            match EXCEPTIONS.iter().position(|e| excused_by(e, &module, to)) {
                Some(k) => used[k] = true,
                None => upward.push(format!("{module} imports {path} (stage {to})")),
            }
        }
    }
    upward.sort();
    upward.dedup();
    assert!(
        upward.is_empty(),
        "imports up the pipeline:\n{}",
        upward.join("\n")
    );
    for (k, (f, t, why)) in EXCEPTIONS.iter().enumerate() {
        assert!(
            used[k],
            "exception {f} -> {t} ({why}) is no longer needed: remove it"
        );
    }
}

#[test]
fn the_layer_check_sees_an_upward_import() {
    assert_eq!(stage("engine/physics/contact/law").map(|s| s.1), Some(6));
    assert_eq!(stage("engine/setup/args").map(|s| s.1), Some(3));
    assert_eq!(
        crate_paths("use crate::engine::physics::Physics;\n#[cfg(test)]\nuse crate::cli;"),
        vec!["engine/physics/Physics"]
    );
    assert!(!excused("engine/physics/contact/law", "engine/compute"));
    assert!(excused("engine/compute/ke", "engine"));
}
