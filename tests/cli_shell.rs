//! `peel completions`, `peel man` and `peel schema`: generated from the clap definition and
//! the types, checked for what a shell, `man` and a validator need.

mod common;

use std::process::Command;

use common::{peel, stderr, stdout, tmp_dir};

/// Every subcommand of `peel`, from the clap definition (`peel --help` lists them).
fn subcommands() -> Vec<String> {
    let help = stdout(&peel(&["--help"]));
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(str::to_string)
        .collect()
}

#[test]
fn bash_completes_commands_and_flags() {
    let dir = tmp_dir("cli-shell", "bash");
    let script = dir.join("peel.bash");
    let o = peel(&["completions", "bash"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    std::fs::write(&script, &o.stdout).unwrap();
    // Source the script in a real bash and call its completion function as readline
    // does: the words, the index of the current one, and (command, current, previous).
    let ask = |words: &[&str]| {
        let cword = words.len() - 1;
        let quoted: Vec<String> = words.iter().map(|w| format!("'{w}'")).collect();
        let out = Command::new("bash")
            .arg("-c")
            .arg(format!(
                "source {}; COMP_WORDS=({}); COMP_CWORD={cword}; COMP_LINE='{}'; \
                 COMP_POINT=${{#COMP_LINE}}; _peel peel '{}' '{}'; \
                 printf '%s\\n' \"${{COMPREPLY[@]}}\"",
                script.display(),
                quoted.join(" "),
                words.join(" "),
                words[cword],
                words[cword - 1],
            ))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let cmds = ask(&["peel", ""]);
    let subs = subcommands();
    assert!(subs.len() >= 14, "{subs:?}");
    for c in &subs {
        assert!(cmds.lines().any(|l| l == c), "{c} not completed: {cmds}");
    }
    assert_eq!(ask(&["peel", "comp"]).trim(), "completions");
    let flags = ask(&["peel", "sweep", "--"]);
    for f in ["--threads", "--shard", "--force-new", "--out"] {
        assert!(flags.lines().any(|l| l == f), "{f}: {flags}");
    }
}

#[test]
fn zsh_and_fish_scripts_name_every_command() {
    let subs = subcommands();
    for (shell, marker) in [("zsh", "#compdef peel"), ("fish", "complete -c peel")] {
        let o = peel(&["completions", shell]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let text = stdout(&o);
        assert!(text.starts_with(marker) || text.contains(marker), "{shell}");
        for c in &subs {
            assert!(text.contains(c.as_str()), "{shell}: {c}");
        }
    }
    assert_eq!(peel(&["completions", "tcsh"]).status.code(), Some(2));
}

#[test]
fn man_pages() {
    let o = peel(&["man"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let page = stdout(&o);
    assert!(page.contains(".TH peel 1"), "{page}");
    for c in subcommands() {
        assert!(
            page.contains(&format!("peel\\-{c}")),
            "{c} in the SUBCOMMANDS section"
        );
    }
    let dir = tmp_dir("cli-shell", "man");
    let o = peel(&["man", "--out", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for c in subcommands() {
        let p = dir.join(format!("peel-{c}.1"));
        let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(text.contains(&format!(".TH peel-{c} 1")), "{}", p.display());
    }
    let sweep = std::fs::read_to_string(dir.join("peel-sweep.1")).unwrap();
    assert!(sweep.contains("\\-\\-threads") && sweep.contains("\\-\\-shard"));
}

#[test]
fn schemas_are_json_schemas_of_each_kind() {
    for kind in ["sweep", "settings", "point", "summary"] {
        let o = peel(&["schema", kind]);
        assert_eq!(o.status.code(), Some(0), "{kind}: {}", stderr(&o));
        let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(s["$schema"], "https://json-schema.org/draft/2020-12/schema");
        assert_eq!(s["type"], "object", "{kind}");
    }
    let point: serde_json::Value =
        serde_json::from_slice(&peel(&["schema", "point"]).stdout).unwrap();
    let required = point["required"].as_array().unwrap();
    for k in [
        "inertia",
        "mass",
        "velocity",
        "class",
        "exponents",
        "settings",
    ] {
        assert!(required.iter().any(|r| r == k), "{k}");
    }
}
