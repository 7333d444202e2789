//! `peel report`: the numbers the docs quote about committed results, generated from the
//! results. A block is the text between `<!-- report:NAME -->` and `<!-- report:end -->`;
//! NAME picks a generator of [`super::report_blocks`] and its arguments. A marker alone on
//! its line opens a block of whole lines (a table); a marker inside a line opens one that
//! ends on that line (a number in a sentence). Markers in fenced code and in code spans are
//! text, so the docs can show them.
//!
//! With `--check` nothing is written: each block that differs is printed as a diff and the
//! exit code is 1, which is how CI keeps the docs and the files in step.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};

use super::report_blocks::{generator, Results, Shape};
use crate::cli::ReportArgs;
use crate::report::usage;

const OPEN: &str = "<!-- report:";
const CLOSE: &str = "-->";
const END: &str = "end";

/// A block of a file: its name, the line of its opening marker, its shape and where its
/// text lies.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Block {
    pub name: String,
    pub line: usize,
    pub shape: Shape,
    /// The byte range of the text between the markers.
    pub text: Range<usize>,
}

/// A marker found on a line: its name, where it starts and ends, and whether it is the
/// line's only content.
struct Marker {
    name: String,
    start: usize,
    end: usize,
    alone: bool,
}

/// The markers of one line (at byte `offset` of the file) outside code spans.
fn markers(line: &str, offset: usize) -> Vec<Marker> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(i) = line[from..].find(OPEN).map(|i| i + from) {
        let Some(close) = line[i..].find(CLOSE).map(|c| c + i) else {
            break;
        };
        from = close + CLOSE.len();
        // An odd number of backticks before it: inside a code span.
        if line[..i].matches('`').count() % 2 == 1 {
            continue;
        }
        out.push(Marker {
            name: line[i + OPEN.len()..close].trim().to_string(),
            start: offset + i,
            end: offset + from,
            alone: line.trim() == line[i..from].trim(),
        });
    }
    out
}

/// The blocks of `text`, or the first marker out of place, named by `origin` and its line.
pub fn parse(text: &str, origin: &str) -> Result<Vec<Block>, String> {
    let mut blocks = Vec::new();
    // The open block: name, line, shape, start of its text.
    let mut open: Option<(String, usize, Shape, usize)> = None;
    let mut fence: Option<&str> = None;
    let mut offset = 0;
    for (n, raw) in text.split_inclusive('\n').enumerate() {
        let line_no = n + 1;
        let line = raw.trim_end_matches(['\n', '\r']);
        let start = offset;
        offset += raw.len();
        let trimmed = line.trim_start();
        if let Some(f) = fence {
            if trimmed.starts_with(f) {
                fence = None;
            }
            continue;
        }
        if let Some(f) = ["```", "~~~"].into_iter().find(|f| trimmed.starts_with(f)) {
            fence = Some(f);
            continue;
        }
        for m in markers(line, start) {
            let at = format!("{origin}:{line_no}");
            match (&open, m.name == END) {
                (None, true) => {
                    return Err(format!("{at}: <!-- report:end --> with no block open"));
                }
                (Some((name, l, _, _)), false) => {
                    return Err(format!(
                        "{at}: <!-- report:{} --> inside the block report:{name} of line {l}, \
                         which has no <!-- report:end --> before it",
                        m.name
                    ));
                }
                (None, false) => {
                    if m.name.is_empty() {
                        return Err(format!("{at}: a report marker with no name"));
                    }
                    let (shape, from) = if m.alone {
                        (Shape::Block, offset)
                    } else {
                        (Shape::Inline, m.end)
                    };
                    open = Some((m.name, line_no, shape, from));
                }
                (Some((name, l, shape, from)), true) => {
                    let to = match shape {
                        Shape::Block if m.alone => start,
                        Shape::Block => {
                            return Err(format!(
                                "{at}: the block report:{name} of line {l} opens on a line of \
                                 its own, so its <!-- report:end --> must stand alone too"
                            ))
                        }
                        Shape::Inline if *l == line_no => m.start,
                        Shape::Inline => {
                            return Err(format!(
                                "{at}: the block report:{name} opens inside line {l}, so it \
                                 must end on that line"
                            ))
                        }
                    };
                    blocks.push(Block {
                        name: name.clone(),
                        line: *l,
                        shape: *shape,
                        text: *from..to,
                    });
                    open = None;
                }
            }
        }
    }
    match open {
        Some((name, l, _, _)) => Err(format!(
            "{origin}:{l}: the block report:{name} has no <!-- report:end -->"
        )),
        None => Ok(blocks),
    }
}

/// `text` with each block's text replaced by what `generate` gives for its name: a block of
/// lines as a blank line, the text and a blank line (so that a table stands apart from the
/// markers), an inline block as the text alone.
pub fn rewrite(
    text: &str,
    blocks: &[Block],
    mut generate: impl FnMut(&Block) -> Result<String>,
) -> Result<String> {
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for b in blocks {
        out.push_str(&text[at..b.text.start]);
        out.push_str(&framed(b.shape, &generate(b)?));
        at = b.text.end;
    }
    out.push_str(&text[at..]);
    Ok(out)
}

fn framed(shape: Shape, generated: &str) -> String {
    let g = generated.trim_end_matches('\n');
    match shape {
        Shape::Block => format!("\n{g}\n\n"),
        Shape::Inline => g.to_string(),
    }
}

/// The files `peel report` reads when none are named, those of them that exist.
fn default_files() -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = [
        "README.md",
        "BENCHMARKS.md",
        "results/paper/REPRODUCTION.md",
    ]
    .iter()
    .map(PathBuf::from)
    .collect();
    if let Ok(dir) = std::fs::read_dir("docs") {
        let mut docs: Vec<PathBuf> = dir
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "md"))
            .collect();
        docs.sort();
        files.extend(docs);
    }
    files.retain(|f| f.is_file());
    if !Path::new("README.md").is_file() {
        return Err(usage(
            "no README.md here: run peel report from the repository's root, or name the files",
        ));
    }
    Ok(files)
}

pub fn report(a: ReportArgs) -> Result<ExitCode> {
    let files = if a.files.is_empty() {
        default_files()?
    } else {
        a.files.clone()
    };
    let results = Results::new(&a.results);
    let (mut blocks_seen, mut differ, mut written) = (0, 0, 0);
    for file in &files {
        let origin = file.display().to_string();
        let text = std::fs::read_to_string(file).map_err(|e| usage(format!("{origin}: {e}")))?;
        let blocks = parse(&text, &origin).map_err(usage)?;
        blocks_seen += blocks.len();
        let new = rewrite(&text, &blocks, |b| {
            let at = format!("{origin}:{}", b.line);
            let g = generator(&b.name).ok_or_else(|| {
                usage(format!(
                    "{at}: no generator for report:{} (peel report knows {})",
                    b.name,
                    known_names()
                ))
            })?;
            if g.shape != b.shape {
                return Err(usage(format!(
                    "{at}: report:{} is {}, its markers {}",
                    b.name,
                    match g.shape {
                        Shape::Block => "a block of lines",
                        Shape::Inline => "text inside a line",
                    },
                    match b.shape {
                        Shape::Block => "stand on lines of their own",
                        Shape::Inline => "stand inside a line",
                    }
                )));
            }
            g.run(&results, &b.name)
                .map_err(|e| usage(format!("{at}: {e:#}")))
        })?;
        if new == text {
            continue;
        }
        if a.check {
            let fresh = parse(&new, &origin).map_err(usage)?;
            for (old, b) in blocks.iter().zip(&fresh) {
                let (was, is) = (&text[old.text.clone()], &new[b.text.clone()]);
                if was != is {
                    differ += 1;
                    print!("{}", diff(&origin, old, was, is));
                }
            }
        } else {
            write_atomic(file, &new)?;
            written += 1;
        }
    }
    if a.check {
        eprintln!(
            "peel report: {blocks_seen} blocks in {} files, {differ} differ from the results",
            files.len()
        );
        return Ok(if differ == 0 {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(1)
        });
    }
    eprintln!(
        "peel report: {blocks_seen} blocks in {} files; rewrote {written}",
        files.len()
    );
    Ok(ExitCode::SUCCESS)
}

fn known_names() -> String {
    let names: Vec<String> = super::report_blocks::GENERATORS
        .iter()
        .map(|g| format!("{}:{}", g.name, g.args))
        .collect();
    names.join(", ")
}

/// Writes `text` to `path` through a temporary file beside it and a rename, so that a
/// reader sees the old file or the new one.
fn write_atomic(path: &Path, text: &str) -> Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.report.tmp"));
    std::fs::write(&tmp, text).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow::Error::new(e).context(format!("cannot rename into {}", path.display()))
    })
}

/// A unified-style diff of one block: the file's text (`-`) against the generated (`+`).
fn diff(origin: &str, b: &Block, was: &str, is: &str) -> String {
    let (a, c): (Vec<&str>, Vec<&str>) = (was.lines().collect(), is.lines().collect());
    let mut out = format!(
        "--- {origin}:{} report:{} (in the file)\n+++ {origin}:{} report:{} (from the results)\n",
        b.line, b.name, b.line, b.name
    );
    // Longest common subsequence of lines: blocks are a few dozen lines at most.
    let mut lcs = vec![vec![0usize; c.len() + 1]; a.len() + 1];
    for i in (0..a.len()).rev() {
        for j in (0..c.len()).rev() {
            lcs[i][j] = if a[i] == c[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < c.len() {
        if i < a.len() && j < c.len() && a[i] == c[j] {
            out.push_str(&format!(" {}\n", a[i]));
            (i, j) = (i + 1, j + 1);
        } else if i < a.len() && (j == c.len() || lcs[i + 1][j] >= lcs[i][j + 1]) {
            out.push_str(&format!("-{}\n", a[i]));
            i += 1;
        } else {
            out.push_str(&format!("+{}\n", c[j]));
            j += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(text: &str) -> Vec<(String, usize, Shape)> {
        parse(text, "f.md")
            .unwrap()
            .into_iter()
            .map(|b| (b.name, b.line, b.shape))
            .collect()
    }

    #[test]
    fn finds_blocks_of_lines_and_inline_blocks() {
        let text = "# T\n<!-- report:classes:a -->\nold\n<!-- report:end -->\n\
                    It took <!-- report:walls:a -->1 s<!-- report:end --> in all.\n";
        assert_eq!(
            names(text),
            vec![
                ("classes:a".into(), 2, Shape::Block),
                ("walls:a".into(), 5, Shape::Inline)
            ]
        );
        let b = parse(text, "f.md").unwrap();
        assert_eq!(&text[b[0].text.clone()], "old\n");
        assert_eq!(&text[b[1].text.clone()], "1 s");
    }

    #[test]
    fn markers_in_code_are_text() {
        let text = "```md\n<!-- report:classes:a -->\n```\nWrite `<!-- report:end -->`.\n";
        assert!(names(text).is_empty());
    }

    #[test]
    fn unmatched_markers_name_file_and_line() {
        let e = parse("a\n<!-- report:classes:a -->\nb\n", "f.md").unwrap_err();
        assert!(
            e.starts_with("f.md:2:") && e.contains("no <!-- report:end -->"),
            "{e}"
        );
        let e = parse("a\n\n<!-- report:end -->\n", "f.md").unwrap_err();
        assert!(
            e.starts_with("f.md:3:") && e.contains("no block open"),
            "{e}"
        );
        let e = parse(
            "<!-- report:x -->\n<!-- report:y -->\n<!-- report:end -->\n",
            "f.md",
        )
        .unwrap_err();
        assert!(
            e.starts_with("f.md:2:") && e.contains("report:x of line 1"),
            "{e}"
        );
        let e = parse("a <!-- report:x -->\n<!-- report:end -->\n", "f.md").unwrap_err();
        assert!(
            e.starts_with("f.md:2:") && e.contains("end on that line"),
            "{e}"
        );
    }

    #[test]
    fn an_unknown_name_is_an_error_naming_file_and_line() {
        let dir = std::env::temp_dir().join(format!("peel-report-unknown-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("doc.md");
        std::fs::write(&f, "x\n<!-- report:nonesuch:a -->\n<!-- report:end -->\n").unwrap();
        let e = report(ReportArgs {
            check: true,
            results: dir.clone(),
            files: vec![f.clone()],
        })
        .unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!(
                "{}:2: no generator for report:nonesuch:a",
                f.display()
            )),
            "{msg}"
        );
        assert!(msg.contains("classes:<dir>"), "{msg}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn rewriting_is_idempotent() {
        let text = "# T\n<!-- report:t -->\nstale\n\n<!-- report:end -->\nAt \
                    <!-- report:n -->?<!-- report:end -->.\n";
        let gen = |b: &Block| -> Result<String> {
            Ok(match b.shape {
                Shape::Block => "| a |\n|---|\n| 1 |\n".to_string(),
                Shape::Inline => "42 s".to_string(),
            })
        };
        let once = rewrite(text, &parse(text, "f.md").unwrap(), gen).unwrap();
        assert_eq!(
            once,
            "# T\n<!-- report:t -->\n\n| a |\n|---|\n| 1 |\n\n<!-- report:end -->\nAt \
             <!-- report:n -->42 s<!-- report:end -->.\n"
        );
        let twice = rewrite(&once, &parse(&once, "f.md").unwrap(), gen).unwrap();
        assert_eq!(once, twice);
    }

    #[test]
    fn a_diff_shows_the_changed_lines() {
        let b = Block {
            name: "t".into(),
            line: 3,
            shape: Shape::Block,
            text: 0..0,
        };
        let d = diff("f.md", &b, "a\nb\nc\n", "a\nB\nc\n");
        assert!(d.contains("--- f.md:3 report:t"), "{d}");
        assert!(d.ends_with(" a\n-b\n+B\n c\n"), "{d}");
    }
}
