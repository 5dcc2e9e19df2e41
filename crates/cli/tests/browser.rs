//! `report.html` in a real browser: a shortened `hexadob reproduce`, its page
//! opened in headless Chromium, and the page must load without a script or
//! console error, with every image decoded and every inline figure laid out,
//! and without horizontal overflow at a 1280 px wide window. A screenshot of
//! the page is kept at `target/browser/report.png` (a CI artifact).
//!
//! How the page is checked: a copy of `report.html` (next to the original, so
//! its relative links and images resolve) gets a first `<script>` in `<head>`
//! that records `window.onerror`, failed resource loads, unhandled rejections
//! and `console.error`; on `load` it measures the page and writes its verdict
//! as JSON into a `<pre id="hexadob-browser-verdict">`, which
//! `chromium --dump-dom` hands back.
//!
//! It needs Debian's `chromium`: `.ci/run` installs it and sets
//! `HEXADOB_BROWSER_TEST=1`. Without the variable the test says "skipped:
//! needs Chromium (HEXADOB_BROWSER_TEST=1)" and passes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;

use common::{hexadob, stderr, stdout};

/// The window the page is checked (and photographed) in, px.
const WINDOW: (u32, u32) = (1280, 2000);

/// Virtual time Chromium gives the page to load and run, ms.
const VIRTUAL_TIME_BUDGET_MS: u32 = 10_000;

/// Longest wall time one Chromium call may take, s.
const CHROMIUM_TIMEOUT_S: u32 = 120;

/// Id of the element the probe writes its verdict into.
const VERDICT_ID: &str = "hexadob-browser-verdict";

/// The probe: the first script of the page.
const PROBE: &str = r#"<script>
(function () {
  var errors = [];
  window.addEventListener('error', function (e) {
    var t = e.target;
    if (t && t !== window && (t.src || t.href)) {
      errors.push('failed to load ' + (t.src || t.href));
    } else {
      errors.push('script error: ' + e.message);
    }
  }, true);
  window.addEventListener('unhandledrejection', function (e) {
    errors.push('unhandled rejection: ' + e.reason);
  });
  var consoleError = console.error;
  console.error = function () {
    errors.push('console.error: ' + Array.prototype.join.call(arguments, ' '));
    consoleError.apply(console, arguments);
  };
  window.addEventListener('load', function () {
    var missing = [];
    var images = document.images;
    for (var i = 0; i < images.length; i++) {
      var img = images[i];
      if (!(img.complete && img.naturalWidth > 0)) {
        missing.push(img.getAttribute('src'));
      }
    }
    var svgs = document.querySelectorAll('figure > svg');
    var empty = [];
    for (var j = 0; j < svgs.length; j++) {
      var r = svgs[j].getBoundingClientRect();
      if (!(r.width > 0 && r.height > 0)) {
        empty.push(j);
      }
    }
    var root = document.documentElement;
    var wide = [];
    var all = document.body.getElementsByTagName('*');
    for (var k = 0; k < all.length; k++) {
      var b = all[k].getBoundingClientRect();
      if (b.right > root.clientWidth + 1 && wide.length < 10) {
        wide.push(all[k].tagName.toLowerCase() + (all[k].id ? '#' + all[k].id : '') +
          ' right=' + Math.round(b.right));
      }
    }
    var verdict = {
      errors: errors,
      images: images.length,
      missing_images: missing,
      inline_figures: svgs.length,
      empty_figures: empty,
      scroll_width: root.scrollWidth,
      client_width: root.clientWidth,
      too_wide: wide
    };
    var pre = document.createElement('pre');
    pre.id = 'hexadob-browser-verdict';
    pre.textContent = JSON.stringify(verdict);
    document.body.appendChild(pre);
  });
})();
</script>"#;

/// The `target/` directory of this build.
fn target_dir() -> PathBuf {
    // CARGO_TARGET_TMPDIR is `<target>/tmp`.
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("CARGO_TARGET_TMPDIR has a parent")
        .to_path_buf()
}

/// `report.html` with the probe as the first element of `<head>`.
fn with_probe(html: &str) -> String {
    let at = html.find("<head>").expect("report.html has a <head>") + "<head>".len();
    format!("{}\n{PROBE}{}", &html[..at], &html[at..])
}

/// Headless Chromium with the flags that work on a closed network as root,
/// a fresh profile in `profile`, and `args` after them.
fn chromium(profile: &Path, args: &[String]) -> Output {
    let out = Command::new("timeout")
        .arg(CHROMIUM_TIMEOUT_S.to_string())
        .arg("chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--no-first-run",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--window-size={},{}", WINDOW.0, WINDOW.1))
        .args(args)
        .output()
        .expect("cannot run chromium (is Debian's chromium installed?)");
    assert!(
        out.status.success(),
        "chromium {args:?} failed ({:?}):\n{}",
        out.status.code(),
        stderr(&out)
    );
    out
}

/// The text of the verdict element in a dumped DOM, unescaped.
fn verdict_of(dom: &str) -> serde_json::Value {
    let open = format!("<pre id=\"{VERDICT_ID}\">");
    let start = dom.find(&open).unwrap_or_else(|| {
        panic!("no verdict in the page (did the load event fire?):\n{dom:.2000}")
    }) + open.len();
    let end = start + dom[start..].find("</pre>").expect("verdict is closed");
    let text = dom[start..end]
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&nbsp;", "\u{a0}")
        .replace("&amp;", "&");
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("verdict {text:?} is not JSON: {e}"))
}

/// Every `href="…"` and `src="…"` of `html` that points at a file.
fn local_targets(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["href=\"", "src=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(attr) {
            rest = &rest[i + attr.len()..];
            let Some(end) = rest.find('"') else { break };
            let target = &rest[..end];
            if !target.starts_with('#') && !target.contains("://") {
                out.push(target.replace("&amp;", "&"));
            }
        }
    }
    out
}

#[test]
fn report_html_renders_cleanly_in_chromium() {
    if std::env::var("HEXADOB_BROWSER_TEST").as_deref() != Ok("1") {
        eprintln!("skipped: needs Chromium (HEXADOB_BROWSER_TEST=1)");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let run = hexadob(
        tmp.path(),
        &[
            "reproduce",
            "--duration-s",
            "2",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}\n{}",
        stdout(&run),
        stderr(&run)
    );
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();

    // Every link and image of the page points at a file that exists.
    let targets = local_targets(&html);
    assert!(!targets.is_empty());
    let broken: Vec<&String> = targets
        .iter()
        .filter(|t| !out.join(t.split('#').next().unwrap_or(t)).exists())
        .collect();
    assert!(broken.is_empty(), "links to missing files: {broken:?}");

    let probed = out.join("report-probe.html");
    std::fs::write(&probed, with_probe(&html)).unwrap();
    let url = format!("file://{}", probed.display());

    let dom = chromium(
        &tmp.path().join("profile-dom"),
        &[
            format!("--virtual-time-budget={VIRTUAL_TIME_BUDGET_MS}"),
            "--dump-dom".into(),
            url.clone(),
        ],
    );
    let verdict = verdict_of(&stdout(&dom));
    eprintln!("browser verdict: {verdict}");
    assert_eq!(verdict["errors"], serde_json::json!([]), "{verdict}");
    assert_eq!(
        verdict["missing_images"],
        serde_json::json!([]),
        "{verdict}"
    );
    assert_eq!(verdict["empty_figures"], serde_json::json!([]), "{verdict}");
    let figures = html.matches("<figure>").count();
    assert!(figures > 0);
    let images = html.matches("<img ").count();
    assert_eq!(verdict["images"], serde_json::json!(images), "{verdict}");
    assert_eq!(
        verdict["inline_figures"].as_u64().unwrap() + images as u64,
        figures as u64,
        "every figure is an inline SVG or an image: {verdict}"
    );
    let (scroll, client) = (
        verdict["scroll_width"].as_u64().unwrap(),
        verdict["client_width"].as_u64().unwrap(),
    );
    assert!(
        scroll <= client,
        "the page is wider than the window ({scroll} > {client} px): {}",
        verdict["too_wide"]
    );

    // The picture, for a human (and the CI artifacts).
    let shots = target_dir().join("browser");
    std::fs::create_dir_all(&shots).unwrap();
    let shot = shots.join("report.png");
    let _ = std::fs::remove_file(&shot);
    chromium(
        &tmp.path().join("profile-shot"),
        &[
            format!("--virtual-time-budget={VIRTUAL_TIME_BUDGET_MS}"),
            format!("--screenshot={}", shot.display()),
            format!("file://{}", out.join("report.html").display()),
        ],
    );
    let png = std::fs::read(&shot).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "screenshot is a PNG");
    eprintln!("screenshot: {}", shot.display());
}

#[test]
fn probe_goes_first_in_head_and_verdict_is_read_back() {
    let page = with_probe("<html><head><title>t</title></head><body></body></html>");
    assert!(page.starts_with("<html><head>\n<script>"));
    assert!(page.find("<script>").unwrap() < page.find("<title>").unwrap());
    let dom = format!(
        "<body><pre id=\"{VERDICT_ID}\">{{\"errors\":[\"a &lt;b&gt; &amp; c\"]}}</pre></body>"
    );
    assert_eq!(
        verdict_of(&dom),
        serde_json::json!({"errors": ["a <b> & c"]})
    );
    assert_eq!(
        local_targets("<a href=\"#x\">.</a><a href=\"r/m.json\">.</a><img src=\"f.png\">"),
        vec!["r/m.json".to_string(), "f.png".to_string()]
    );
}
