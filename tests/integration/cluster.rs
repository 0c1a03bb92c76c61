//! The cluster recipes of `examples/cluster/`: Slurm's `sweep.sbatch`, GNU
//! parallel's `parallel.sh` and the Kubernetes indexed Job `job.yaml` run
//! one and the same `gridnav sweep` command, each with the shard index
//! from its scheduler's variable and the shard count the scheduler runs;
//! `job.yaml` is a `batch/v1` indexed Job; that command, run for every
//! index as the recipes run it, merges into the unsharded sweep; and
//! `docs/cluster.md` links the recipes instead of copying their commands.
//! `tests/cluster/slurm.sh` and `tests/cluster/parallel.sh` run the first
//! two under a real Slurm and a real GNU parallel.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::support::{root, scratch};

fn read(relative: &str) -> String {
    std::fs::read_to_string(root().join(relative)).unwrap_or_else(|e| panic!("{relative}: {e}"))
}

// ---------------------------------------------------------------------
// A reader of the YAML subset job.yaml uses, no more: block mappings and
// block sequences by indentation (spaces only), `key: value` and `key:`
// with its block below, `- value` and `- key: value` items, plain, 'single'
// and "double" quoted one-line scalars (no escapes), whole-line and
// trailing ` #` comments. Anything else (flow `[..]` / `{..}` collections,
// anchors, tags, block scalars `|` `>`, multi-line scalars, several
// documents, tabs) is refused with its line number, not guessed at.
// Every scalar stays text (`4`, `true` are the strings "4", "true").

/// A YAML value as the reader makes it.
#[derive(Debug)]
enum Yaml {
    Map(Vec<(String, Yaml)>),
    List(Vec<Yaml>),
    Text(String),
}

impl Yaml {
    /// The value at a dotted path (`spec.template.spec.containers.0`),
    /// list items by index; panics naming the path when it is missing.
    fn at(&self, path: &str) -> &Yaml {
        let mut v = self;
        for part in path.split('.') {
            v = match v {
                Yaml::Map(entries) => entries.iter().find(|(k, _)| k == part).map(|(_, x)| x),
                Yaml::List(items) => part.parse::<usize>().ok().and_then(|i| items.get(i)),
                Yaml::Text(_) => None,
            }
            .unwrap_or_else(|| panic!("job.yaml: no {path} (at {part})"));
        }
        v
    }

    fn text(&self, path: &str) -> &str {
        match self.at(path) {
            Yaml::Text(s) => s,
            other => panic!("job.yaml: {path} is not a scalar: {other:?}"),
        }
    }

    fn list(&self, path: &str) -> &[Yaml] {
        match self.at(path) {
            Yaml::List(items) => items,
            other => panic!("job.yaml: {path} is not a list: {other:?}"),
        }
    }

    /// Every scalar as `path=value`, in document order (the form the
    /// `PyYAML` cross-check prints).
    fn flatten(&self, prefix: &str, out: &mut Vec<String>) {
        let join = |k: &str| {
            if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            }
        };
        match self {
            Yaml::Map(entries) => {
                for (k, v) in entries {
                    v.flatten(&join(k), out);
                }
            }
            Yaml::List(items) => {
                for (i, v) in items.iter().enumerate() {
                    v.flatten(&join(&i.to_string()), out);
                }
            }
            Yaml::Text(s) => out.push(format!("{prefix}={s}")),
        }
    }
}

/// One line that holds something: its number, indentation and text.
struct Line {
    number: usize,
    indent: usize,
    text: String,
}

fn read_yaml(source: &str) -> Yaml {
    let mut lines: Vec<Line> = Vec::new();
    for (i, raw) in source.lines().enumerate() {
        let number = i + 1;
        assert!(!raw.contains('\t'), "job.yaml:{number}: a tab");
        let text = strip_comment(raw).trim_end();
        let content = text.trim_start();
        if content.is_empty() {
            continue;
        }
        assert!(
            content != "---" && content != "..." && !content.starts_with('%'),
            "job.yaml:{number}: several documents or a directive: not in the subset this reader reads"
        );
        lines.push(Line {
            number,
            indent: text.len() - content.len(),
            text: content.to_string(),
        });
    }
    assert!(!lines.is_empty(), "job.yaml: empty");
    assert_eq!(lines[0].indent, 0, "job.yaml:{}: indented", lines[0].number);
    let mut pos = 0;
    let doc = block(&mut lines, &mut pos, 0);
    if let Some(line) = lines.get(pos) {
        panic!("job.yaml:{}: out of place (indentation?)", line.number);
    }
    doc
}

/// The line without its comment: from a `#` that starts the line or
/// follows a space, outside quotes (a quote counts when it starts a word).
fn strip_comment(line: &str) -> &str {
    let bytes = line.as_bytes();
    let mut quote: Option<u8> = None;
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let word_start = i == 0 || bytes[i - 1] == b' ';
        match quote {
            Some(q) if c == q => {
                if q == b'\'' && bytes.get(i + 1) == Some(&b'\'') {
                    i += 1; // '' inside '...' is one quote
                } else {
                    quote = None;
                }
            }
            None if (c == b'\'' || c == b'"') && word_start => quote = Some(c),
            None if c == b'#' && word_start => return &line[..i],
            Some(_) | None => {}
        }
        i += 1;
    }
    line
}

fn is_item(text: &str) -> bool {
    text == "-" || text.starts_with("- ")
}

/// `key: rest` (rest possibly empty) when the text is a mapping entry.
fn split_key(text: &str) -> Option<(&str, &str)> {
    let (key, rest) = match text.find(": ") {
        Some(at) => (&text[..at], text[at + 2..].trim_start()),
        None => (text.strip_suffix(':')?, ""),
    };
    let plain = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-./".contains(c));
    plain.then_some((key, rest))
}

fn scalar(text: &str, number: usize) -> Yaml {
    let quoted = |q: char| {
        let inner = text
            .strip_prefix(q)
            .and_then(|t| t.strip_suffix(q))
            .filter(|_| text.len() >= 2)
            .unwrap_or_else(|| panic!("job.yaml:{number}: unclosed quote: {text}"));
        inner.to_string()
    };
    let value = match text.chars().next() {
        Some('\'') => quoted('\'').replace("''", "'"),
        Some('"') => {
            let inner = quoted('"');
            assert!(
                !inner.contains('\\'),
                "job.yaml:{number}: an escape in a double-quoted scalar: not in the subset this reader reads"
            );
            inner
        }
        Some(c) if "[{&*!|>%@`".contains(c) => {
            panic!("job.yaml:{number}: `{c}`: not in the subset this reader reads: {text}")
        }
        _ => text.to_string(),
    };
    Yaml::Text(value)
}

/// The block at `indent` starting at `pos`: a list or a mapping.
fn block(lines: &mut [Line], pos: &mut usize, indent: usize) -> Yaml {
    if is_item(&lines[*pos].text) {
        list(lines, pos, indent)
    } else {
        map(lines, pos, indent)
    }
}

fn map(lines: &mut [Line], pos: &mut usize, indent: usize) -> Yaml {
    let mut entries: Vec<(String, Yaml)> = Vec::new();
    while *pos < lines.len() && lines[*pos].indent == indent && !is_item(&lines[*pos].text) {
        let number = lines[*pos].number;
        let text = lines[*pos].text.clone();
        let (key, rest) = split_key(&text)
            .unwrap_or_else(|| panic!("job.yaml:{number}: not `key: value`: {text}"));
        assert!(
            entries.iter().all(|(k, _)| k != key),
            "job.yaml:{number}: {key} given twice"
        );
        *pos += 1;
        let next = lines.get(*pos).map(|l| (l.indent, is_item(&l.text)));
        let value = if !rest.is_empty() {
            scalar(rest, number)
        } else if let Some((deeper, _)) = next.filter(|(i, _)| *i > indent) {
            block(lines, pos, deeper)
        } else if next == Some((indent, true)) {
            // A list may sit at its key's own indentation.
            list(lines, pos, indent)
        } else {
            Yaml::Text(String::new())
        };
        entries.push((key.to_string(), value));
    }
    Yaml::Map(entries)
}

fn list(lines: &mut [Line], pos: &mut usize, indent: usize) -> Yaml {
    let mut items = Vec::new();
    while *pos < lines.len() && lines[*pos].indent == indent && is_item(&lines[*pos].text) {
        let number = lines[*pos].number;
        let text = lines[*pos].text.clone();
        let rest = text[1..].trim_start();
        if rest.is_empty() {
            *pos += 1;
            let deeper = lines
                .get(*pos)
                .map(|l| l.indent)
                .filter(|i| *i > indent)
                .unwrap_or_else(|| panic!("job.yaml:{number}: an empty item"));
            items.push(block(lines, pos, deeper));
        } else if split_key(rest).is_some() {
            // `- key: value`: a mapping whose keys sit in rest's column.
            let column = indent + text.len() - rest.len();
            lines[*pos].indent = column;
            lines[*pos].text = rest.to_string();
            items.push(map(lines, pos, column));
        } else {
            items.push(scalar(rest, number));
            *pos += 1;
        }
    }
    Yaml::List(items)
}

// ---------------------------------------------------------------------
// The recipes.

/// What one recipe runs: how it sets the shard index `I`, and the command.
struct Recipe {
    file: &'static str,
    index: String,
    command: String,
}

/// Splits `I=<index>; <command>` (parallel's and the Job's one-liners).
fn split_index(file: &'static str, line: &str) -> Recipe {
    let (index, command) = line
        .strip_prefix("I=")
        .and_then(|l| l.split_once("; "))
        .unwrap_or_else(|| panic!("{file}: no `I=...; command` in {line}"));
    Recipe {
        file,
        index: index.to_string(),
        command: command.to_string(),
    }
}

fn sbatch() -> (Recipe, usize) {
    let file = "examples/cluster/sweep.sbatch";
    let text = read(file);
    let one = |prefix: &str| {
        let found: Vec<&str> = text.lines().filter(|l| l.starts_with(prefix)).collect();
        assert_eq!(
            found.len(),
            1,
            "{file}: one line starting {prefix:?}: {found:?}"
        );
        found[0]
    };
    let array = one("#SBATCH --array=1-");
    let tasks = array["#SBATCH --array=1-".len()..]
        .trim()
        .parse()
        .unwrap_or_else(|_| panic!("{file}: {array}: not 1-N"));
    let recipe = Recipe {
        file,
        index: one("I=")["I=".len()..].to_string(),
        command: one("\"$GRIDNAV\" sweep").to_string(),
    };
    assert!(
        text.contains("\nGRIDNAV=${GRIDNAV:-gridnav}\n"),
        "{file}: GRIDNAV's default"
    );
    assert!(
        text.contains("\nSPEC=${SPEC:-examples/cluster/sweep.toml}\n"),
        "{file}: SPEC's default"
    );
    (recipe, tasks)
}

fn parallel() -> (Recipe, Vec<String>, String) {
    let file = "examples/cluster/parallel.sh";
    let text = read(file);
    let quoted: Vec<&str> = text
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("'I={}; "))
        .collect();
    assert_eq!(
        quoted.len(),
        1,
        "{file}: one 'I={{}}; ...' line: {quoted:?}"
    );
    let (command, inputs) = quoted[0]
        .split_once("' ::: ")
        .unwrap_or_else(|| panic!("{file}: no `' ::: 1 2 ...` after the command"));
    let recipe = split_index(file, &format!("I={{}}; {command}"));
    let merge: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("\"$GRIDNAV\" merge"))
        .collect();
    assert_eq!(merge.len(), 1, "{file}: one merge line: {merge:?}");
    assert!(
        text.contains("\nexport GRIDNAV=${GRIDNAV:-gridnav}\n"),
        "{file}: GRIDNAV's default"
    );
    assert!(
        text.contains("\nexport SPEC=${SPEC:-examples/cluster/sweep.toml}\n"),
        "{file}: SPEC's default"
    );
    (
        recipe,
        inputs.split_whitespace().map(String::from).collect(),
        merge[0].to_string(),
    )
}

fn job() -> Yaml {
    read_yaml(&read("examples/cluster/job.yaml"))
}

/// The Job's container command: `sh -c 'I=...; command'`.
fn job_recipe(doc: &Yaml) -> Recipe {
    let command = doc.list("spec.template.spec.containers.0.command");
    let words: Vec<&str> = command
        .iter()
        .map(|w| match w {
            Yaml::Text(s) => s.as_str(),
            other => panic!("job.yaml: a command word is not a scalar: {other:?}"),
        })
        .collect();
    assert_eq!(
        words.len(),
        3,
        "job.yaml: the command is sh -c '...': {words:?}"
    );
    assert_eq!(
        &words[..2],
        ["sh", "-c"],
        "job.yaml: the command is sh -c '...'"
    );
    split_index("examples/cluster/job.yaml", words[2])
}

/// The container's environment, by name.
fn job_env(doc: &Yaml, name: &str) -> String {
    doc.list("spec.template.spec.containers.0.env")
        .iter()
        .find(|e| e.text("name") == name)
        .unwrap_or_else(|| panic!("job.yaml: no env {name}"))
        .text("value")
        .to_string()
}

/// The shell words of a command with only "double" quotes and no escapes.
fn words(command: &str) -> Vec<String> {
    command
        .split_whitespace()
        .map(|w| w.trim_matches('"').to_string())
        .collect()
}

/// The value after `flag` in the words.
fn after<'a>(words: &'a [String], flag: &str) -> &'a str {
    let at = words
        .iter()
        .position(|w| w == flag)
        .unwrap_or_else(|| panic!("no {flag} in {words:?}"));
    &words[at + 1]
}

#[test]
fn cluster_recipes_run_one_sweep_command_each_index_from_its_scheduler() {
    let (slurm, tasks) = sbatch();
    let (gnu, inputs, merge) = parallel();
    let doc = job();
    let kube = job_recipe(&doc);

    // One command, word for word, in all three.
    for r in [&gnu, &kube] {
        assert_eq!(
            r.command, slurm.command,
            "{} runs another command than {}",
            r.file, slurm.file
        );
    }
    let w = words(&slurm.command);
    assert_eq!(&w[..2], ["$GRIDNAV", "sweep"], "{}", slurm.command);
    assert_eq!(after(&w, "--spec"), "$SPEC");
    assert!(
        w.iter().any(|x| x == "--no-timing"),
        "--no-timing: the shards' files must be comparable"
    );
    assert_eq!(after(&w, "--out"), "part$I", "each shard its own folder");
    let shard = after(&w, "--shard");
    let count: usize = shard
        .strip_prefix("$I/")
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("--shard {shard}: not $I/N"));
    assert_eq!(count, 4);

    // The index from each scheduler's variable, over 1..=count.
    assert_eq!(slurm.index, "$SLURM_ARRAY_TASK_ID");
    assert_eq!(
        tasks, count,
        "sweep.sbatch: --array=1-N with N the shard count"
    );
    assert_eq!(gnu.index, "{}");
    let expected: Vec<String> = (1..=count).map(|i: usize| i.to_string()).collect();
    assert_eq!(inputs, expected, "parallel.sh: ::: 1 .. N");
    let parts: Vec<String> = (1..=count).map(|i| format!("part{i}")).collect();
    assert_eq!(
        merge,
        format!("\"$GRIDNAV\" merge --quiet merged {}", parts.join(" ")),
        "parallel.sh merges every shard's folder"
    );
    assert_eq!(
        kube.index, "$((JOB_COMPLETION_INDEX + 1))",
        "job.yaml: 0-based index + 1"
    );
    assert_eq!(doc.text("spec.completions"), count.to_string());
    let parallelism: usize = doc.text("spec.parallelism").parse().unwrap();
    assert!(
        (1..=count).contains(&parallelism),
        "spec.parallelism {parallelism}"
    );

    // The same spec: sweep.toml, beside the recipes; the Job's from a
    // ConfigMap of it, mounted where SPEC points.
    assert_eq!(job_env(&doc, "GRIDNAV"), "gridnav");
    let spec = job_env(&doc, "SPEC");
    let (mount, name) = spec.rsplit_once('/').unwrap();
    assert_eq!(name, "sweep.toml");
    let mounts = doc.list("spec.template.spec.containers.0.volumeMounts");
    let volume = mounts
        .iter()
        .find(|m| m.text("mountPath") == mount)
        .unwrap_or_else(|| panic!("job.yaml: nothing mounted at {mount}"))
        .text("name");
    let config_map = doc
        .list("spec.template.spec.volumes")
        .iter()
        .find(|v| v.text("name") == volume)
        .unwrap()
        .text("configMap.name");
    let yaml = read("examples/cluster/job.yaml");
    let create =
        format!("kubectl create configmap {config_map} --from-file=examples/cluster/sweep.toml");
    assert!(
        yaml.contains(&create),
        "job.yaml tells how to make its ConfigMap: {create}"
    );
    assert!(root().join("examples/cluster/sweep.toml").is_file());
}

#[test]
fn cluster_job_yaml_is_a_batch_v1_indexed_job() {
    let doc = job();
    assert_eq!(doc.text("apiVersion"), "batch/v1");
    assert_eq!(doc.text("kind"), "Job");
    assert!(!doc.text("metadata.name").is_empty());
    assert_eq!(doc.text("spec.completionMode"), "Indexed");
    assert_eq!(doc.text("spec.completions"), "4");
    assert!(doc.text("spec.parallelism").parse::<u32>().is_ok());
    let restart = doc.text("spec.template.spec.restartPolicy");
    assert!(
        restart == "Never" || restart == "OnFailure",
        "a Job's pods restart Never or OnFailure, not {restart}"
    );
    let containers = doc.list("spec.template.spec.containers");
    assert_eq!(containers.len(), 1);
    for key in ["name", "image"] {
        assert!(
            !doc.text(&format!("spec.template.spec.containers.0.{key}"))
                .is_empty()
        );
    }

    // The reader reads what a real YAML parser reads, where there is one.
    let mut ours = Vec::new();
    doc.flatten("", &mut ours);
    let path = root().join("examples/cluster/job.yaml");
    match pyyaml_flatten(&path) {
        Some(theirs) => assert_eq!(
            ours, theirs,
            "the line reader and PyYAML disagree on job.yaml"
        ),
        None => println!(
            "note: python3 with PyYAML (python3-yaml) not found: job.yaml checked by the line reader alone"
        ),
    }
}

/// job.yaml's scalars as `path=value` by `PyYAML` (`yaml.safe_load`), or
/// `None` when python3 or its yaml module is missing.
fn pyyaml_flatten(path: &Path) -> Option<Vec<String>> {
    const SCRIPT: &str = r#"
import sys, yaml
def walk(prefix, v):
    if isinstance(v, dict):
        for k, x in v.items():
            walk(prefix + [str(k)], x)
    elif isinstance(v, list):
        for i, x in enumerate(v):
            walk(prefix + [str(i)], x)
    else:
        s = "" if v is None else "true" if v is True else "false" if v is False else str(v)
        print(".".join(prefix) + "=" + s)
walk([], yaml.safe_load(open(sys.argv[1])))
"#;
    let has_yaml = Command::new("python3")
        .args(["-c", "import yaml"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_yaml {
        return None;
    }
    let o = Command::new("python3")
        .args(["-c", SCRIPT])
        .arg(path)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "PyYAML: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    Some(
        String::from_utf8(o.stdout)
            .unwrap()
            .lines()
            .map(String::from)
            .collect(),
    )
}

#[test]
fn cluster_line_reader_refuses_what_it_does_not_read() {
    for (source, why) in [
        ("a: [1, 2]\n", "flow"),
        ("a: |\n  text\n", "block scalar"),
        ("a: &x 1\n", "anchor"),
        ("a:\n\tb: 1\n", "tab"),
        ("a: 1\na: 2\n", "twice"),
        ("a:\n    b: 1\n  c: 2\n", "indentation"),
        ("a: 'open\n", "unclosed"),
    ] {
        let refused = std::panic::catch_unwind(|| read_yaml(source)).is_err();
        assert!(refused, "{why}: {source:?} read");
    }
    let doc = read_yaml("k: v # comment\nl:\n- 'it''s'\n- \"a # b\"\n- m: 1\n  n: 2\n");
    let mut flat = Vec::new();
    doc.flatten("", &mut flat);
    assert_eq!(flat, ["k=v", "l.0=it's", "l.1=a # b", "l.2.m=1", "l.2.n=2"]);
}

/// A folder's files but sweep.lock, with their bytes, by name.
fn sweep_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(Result::unwrap)
        .filter(|e| e.file_name() != "sweep.lock")
        .map(|e| {
            assert!(
                e.file_type().unwrap().is_file(),
                "{}: a folder",
                e.path().display()
            );
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

fn run(what: &str, cmd: &mut Command) {
    let o = cmd.output().unwrap();
    assert!(
        o.status.success(),
        "{what}: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn cluster_recipes_shards_merge_into_the_unsharded_sweep() {
    let dir = scratch("cluster-recipes");
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_gridnav"));
    let spec = root().join("examples/cluster/sweep.toml");
    let gridnav = |args: &[&str], at: &Path| {
        let mut c = Command::new(&bin);
        c.args(args).current_dir(at);
        c
    };
    run(
        "the unsharded sweep",
        gridnav(&["sweep", "--spec"], &dir).arg(&spec).args([
            "--no-timing",
            "--quiet",
            "--out",
            "full",
        ]),
    );
    let full = sweep_files(&dir.join("full"));
    assert!(full.iter().any(|(n, _)| n == "runs.csv"));

    // sweep.sbatch as each array task runs it (a plain bash script with
    // SLURM_ARRAY_TASK_ID set), and the Job's command as each pod runs it.
    let kube = job_recipe(&job()).command;
    let kube = format!("I=$((JOB_COMPLETION_INDEX + 1)); {kube}");
    for (name, shard) in [("slurm", None), ("kube", Some(kube.as_str()))] {
        let at = dir.join(name);
        std::fs::create_dir_all(&at).unwrap();
        for i in 1..=4 {
            let mut c = match shard {
                None => {
                    let mut c = Command::new("bash");
                    c.arg(root().join("examples/cluster/sweep.sbatch"))
                        .env("SLURM_ARRAY_TASK_ID", i.to_string());
                    c
                }
                Some(line) => {
                    let mut c = Command::new("sh");
                    c.args(["-c", line])
                        .env("JOB_COMPLETION_INDEX", (i - 1).to_string());
                    c
                }
            };
            c.env("GRIDNAV", &bin).env("SPEC", &spec).current_dir(&at);
            run(&format!("{name} shard {i}"), &mut c);
        }
        run(
            &format!("{name}: merge"),
            &mut gridnav(
                &[
                    "merge", "--quiet", "merged", "part1", "part2", "part3", "part4",
                ],
                &at,
            ),
        );
        let merged = sweep_files(&at.join("merged"));
        let names = |f: &[(String, Vec<u8>)]| f.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
        assert_eq!(
            names(&merged),
            names(&full),
            "{name}: the merged folder's files"
        );
        for ((n, a), (_, b)) in merged.iter().zip(&full) {
            assert!(
                a == b,
                "{name}: merged {n} differs from the unsharded sweep's"
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cluster_docs_link_the_recipes_and_copy_no_command() {
    let page = read("docs/cluster.md");
    for file in [
        "examples/cluster/sweep.sbatch",
        "examples/cluster/parallel.sh",
        "examples/cluster/job.yaml",
        "examples/cluster/sweep.toml",
        "tests/cluster/slurm.sh",
        "tests/cluster/parallel.sh",
    ] {
        // A link from docs/ up to the file (the page's relative links are
        // checked to lead to files below).
        let link = format!("/{file})");
        assert!(
            page.contains(&link),
            "docs/cluster.md does not link {file} (as {link})"
        );
    }
    // Every relative link of the page leads to a file.
    for (at, _) in page.match_indices("](") {
        let target = &page[at + 2..];
        let target = &target[..target.find(')').unwrap()];
        let target = target.split('#').next().unwrap();
        if target.is_empty() || target.contains("://") {
            continue;
        }
        assert!(
            root().join("docs").join(target).exists(),
            "docs/cluster.md links {target}, which does not exist"
        );
    }
    // No recipe's command copied: no `--shard` with a variable index.
    let (slurm, _) = sbatch();
    assert!(
        !page.contains(&slurm.command),
        "docs/cluster.md copies the recipes' command"
    );
    for line in page.lines().filter(|l| l.contains("--shard")) {
        assert!(
            !line.contains('$') && !line.contains("{}"),
            "docs/cluster.md copies a recipe's command line instead of linking it: {line}"
        );
    }
}
