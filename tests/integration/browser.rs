//! The main job's report page in a real browser (headless Chromium): no
//! console error, every figure rendered at a non-zero size, the first
//! screen not blank, an animation's frame changing after play, and the
//! first contentful paint under a second (the page's target, measured; a
//! slow machine prints it rather than failing).
//!
//! The test skips with a notice when no Chromium is on the machine
//! (`GRIDNAV_CHROMIUM` names one; else `chromium`, `chromium-browser`,
//! `google-chrome` on the PATH); with `GRIDNAV_REQUIRE_BROWSER=1`, as
//! `.ci/run` sets it, a missing browser is a failure.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::support::scratch;

/// The browser to use, if any.
fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("GRIDNAV_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .flat_map(|name| std::env::split_paths(&path).map(move |d| d.join(name)))
        .find(|p| p.is_file())
}

/// Chromium's flags for a headless run that reaches nothing on the
/// network, with its own empty profile.
fn headless(exe: &Path, profile: &Path) -> Command {
    let mut c = Command::new(exe);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .stdin(Stdio::null());
    c
}

/// Runs `c` for at most 120 s; its stdout.
fn run(mut c: Command) -> String {
    let mut child = c
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromium starts");
    let out = child.stdout.take().expect("stdout");
    let reader = std::thread::spawn(move || std::io::read_to_string(out).unwrap_or_default());
    let start = Instant::now();
    loop {
        if child.try_wait().expect("wait").is_some() {
            break;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("chromium did not finish in 120 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    reader.join().unwrap_or_default()
}

/// The probe injected at the top of a copy of the page: it records console
/// errors and uncaught exceptions, and after the load measures every
/// figure, presses the first player's play button, waits, and writes what
/// it saw into the page as JSON.
const PROBE: &str = r#"<script>//<![CDATA[
(function () {
  var errors = [];
  var oe = console.error;
  console.error = function () { errors.push(Array.prototype.join.call(arguments, " ")); oe.apply(console, arguments); };
  window.addEventListener("error", function (e) { errors.push("uncaught: " + e.message); });
  window.addEventListener("load", function () {
    var figs = [].slice.call(document.querySelectorAll("figure"));
    var empty = figs.filter(function (f) {
      var s = f.querySelector("svg");
      var r = s ? s.getBoundingClientRect() : {width: 0, height: 0};
      return !(r.width > 0 && r.height > 0);
    }).length;
    var players = [].slice.call(document.querySelectorAll("figure.player"));
    var p = players[0], before = p ? p.getAttribute("data-frame") : "none";
    var marks = p ? p.querySelectorAll("svg *").length : 0;
    if (p) { p.querySelector("button.play").click(); }
    setTimeout(function () {
      var fcp = performance.getEntriesByType("paint").filter(function (e) { return e.name === "first-contentful-paint"; });
      var out = {errors: errors, figures: figs.length, empty: empty, players: players.length,
        marks: marks, before: before, after: p ? p.getAttribute("data-frame") : "none",
        fcp: fcp.length ? fcp[0].startTime : -1};
      var pre = document.createElement("pre");
      pre.id = "gridnav-probe";
      pre.textContent = JSON.stringify(out);
      document.body.appendChild(pre);
    }, 1500);
  });
})();
//]]></script>"#;

/// The value of `"key":` in the probe's flat JSON, as text.
fn field<'a>(json: &'a str, key: &str) -> &'a str {
    let at = json
        .find(&format!("\"{key}\":"))
        .unwrap_or_else(|| panic!("{key} in {json}"));
    let rest = &json[at + key.len() + 3..];
    let end = if rest.starts_with('[') {
        rest.find(']').map_or(rest.len(), |i| i + 1)
    } else {
        rest.find([',', '}']).unwrap_or(rest.len())
    };
    &rest[..end]
}

#[test]
fn the_report_page_renders_plays_and_logs_no_error_in_headless_chromium() {
    let Some(exe) = chromium() else {
        assert!(
            std::env::var_os("GRIDNAV_REQUIRE_BROWSER").is_none(),
            "GRIDNAV_REQUIRE_BROWSER is set but no Chromium was found"
        );
        eprintln!(
            "notice: no Chromium on this machine (set GRIDNAV_CHROMIUM or install Debian's chromium): the browser test is skipped"
        );
        return;
    };
    let dir = scratch("browser");
    let o = Command::new(env!("CARGO_BIN_EXE_gridnav"))
        .args(["--out", "o", "--no-timing"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = std::fs::read_to_string(dir.join("o/index.html")).unwrap();
    let probed = page.replacen("<head>", &format!("<head>{PROBE}"), 1);
    std::fs::write(dir.join("o/probe.html"), probed).unwrap();

    let mut dump = headless(&exe, &dir.join("profile-dom"));
    dump.args(["--virtual-time-budget=10000", "--dump-dom"])
        .arg(format!("file://{}", dir.join("o/probe.html").display()));
    let dom = run(dump);
    let json = dom
        .split("<pre id=\"gridnav-probe\">")
        .nth(1)
        .and_then(|s| s.split("</pre>").next())
        .unwrap_or_else(|| panic!("the probe's report in the page: {} bytes of DOM", dom.len()))
        .replace("&quot;", "\"");
    assert_eq!(field(&json, "errors"), "[]", "console errors: {json}");
    let figures: usize = field(&json, "figures").parse().unwrap();
    assert!(figures >= 30, "{json}");
    assert_eq!(field(&json, "empty"), "0", "figures without a size: {json}");
    let players: usize = field(&json, "players").parse().unwrap();
    assert!(players >= 4, "{json}");
    let marks: usize = field(&json, "marks").parse().unwrap();
    assert!(marks > 20, "the first player draws its map: {json}");
    assert_ne!(
        field(&json, "before"),
        field(&json, "after"),
        "play moves the frame: {json}"
    );
    let fcp: f64 = field(&json, "fcp").parse().unwrap();
    eprintln!("first contentful paint: {fcp:.0} ms (target < 1000 ms)");
    assert!(fcp > 0.0, "a first contentful paint: {json}");

    let shot = dir.join("first-screen.png");
    let mut screen = headless(&exe, &dir.join("profile-shot"));
    screen
        .args(["--window-size=1280,800"])
        .arg(format!("--screenshot={}", shot.display()))
        .arg(format!("file://{}", dir.join("o/index.html").display()));
    run(screen);
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&shot).expect("a screenshot"),
    ));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    assert_eq!((info.width, info.height), (1280, 800));
    let px = info.color_type.samples();
    let pixels = &buf[..info.buffer_size()];
    let first = &pixels[..px];
    let differ = pixels.chunks(px).filter(|p| *p != first).count();
    let share = differ as f64 / f64::from(info.width * info.height);
    assert!(
        share > 0.01,
        "the first screen is blank: {:.2} % of its pixels differ from the first",
        share * 100.0
    );
}
