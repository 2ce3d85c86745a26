//! The page: scene and episodes in, one self-contained HTML string out.
//!
//! Layout of the file: the viewer's CSS; a classic script that collects `window.onerror` and
//! unhandled promise rejections into `<pre id="armgym-errors">` (so a headless browser's
//! `--dump-dom` shows them); the data as JSON in `<script type="application/json">`; the three
//! vendored three.js sources as `<script type="text/plain">` blocks; the viewer as an inline
//! module. The viewer turns the three.js sources into `blob:` module URLs, rewriting their
//! `import … from` specifiers to each other's URLs, and imports them — inline modules and
//! blob URLs work from `file://` in Chromium, where a module `src` on disk would be refused
//! as a cross-origin load. Nothing is fetched.

use crate::episode::check_episode;
use crate::three;
use crate::{Scene, ViewEpisode, ViewError};
use armgym_kinematics::Robot;
use serde::Serialize;

const CSS: &str = include_str!("../assets/viewer.css");
const VIEWER_JS: &str = include_str!("../assets/viewer.js");
const CONTROLS_HTML: &str = include_str!("../assets/controls.html");

/// How the page plays the episodes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PageOptions {
    /// The page's title (also shown above the controls).
    pub title: String,
    /// Playback time of one frame at speed 1 (s).
    pub frame_seconds: f64,
}

impl PageOptions {
    /// A title and 0.1 s per frame.
    pub fn titled(title: &str) -> PageOptions {
        PageOptions {
            title: title.to_string(),
            frame_seconds: 0.1,
        }
    }
}

#[derive(Serialize)]
struct Data<'a> {
    title: &'a str,
    frame_seconds: f64,
    three_version: &'a str,
    scene: &'a Scene,
    episodes: &'a [ViewEpisode],
}

/// `s` with the five HTML-special characters escaped.
fn escape_html(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The data block's JSON. `<` only occurs inside JSON strings, where `\u003c` means the same,
/// so no `</script>` or `<!--` in a label can end or confuse the block.
fn data_json(data: &Data<'_>) -> String {
    serde_json::to_string(data)
        .unwrap_or_else(|_| unreachable!("plain data with finite numbers serialises"))
        .replace('<', "\\u003c")
}

/// The self-contained HTML page that shows `scene` and animates `episodes` (at least one)
/// with three.js. The page computes every link pose from the scene's DH table and each frame's
/// joint values in double precision (`window.armgymView.fk`), so it needs no precomputed poses;
/// trails and smoothed paths are drawn as given. `robot` must be the robot of `scene` and
/// checks the episodes.
///
/// # Errors
/// [`ViewError::NoEpisodes`]; as [`ViewEpisode::trajectory`] for a frame of the wrong length
/// or a non-finite value; [`ViewError::Shape`] when a path does not have one point per frame.
pub fn page(
    robot: &Robot,
    scene: &Scene,
    episodes: &[ViewEpisode],
    options: &PageOptions,
) -> Result<String, ViewError> {
    if episodes.is_empty() {
        return Err(ViewError::NoEpisodes);
    }
    for (i, e) in episodes.iter().enumerate() {
        check_episode(robot, i, e)?;
    }
    let data = data_json(&Data {
        title: &options.title,
        frame_seconds: options.frame_seconds,
        three_version: three::VERSION,
        scene,
        episodes,
    });
    let title = escape_html(&options.title);
    let mut html = String::with_capacity(
        data.len() + three::CORE.len() + three::MODULE.len() + three::ORBIT_CONTROLS.len() + 64_000,
    );
    html.push_str("<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    html.push_str(&format!("<title>{title}</title>\n"));
    html.push_str("<meta name=\"generator\" content=\"armgym view\">\n");
    html.push_str(&format!(
        "<!-- three.js {} (npm), embedded below under its licence:\n{}-->\n",
        three::VERSION,
        three::LICENSE
    ));
    html.push_str(&format!("<style>\n{CSS}</style>\n</head>\n<body>\n"));
    html.push_str(ERROR_COLLECTOR);
    html.push_str(&CONTROLS_HTML.replace("{{TITLE}}", &title));
    html.push_str("<script type=\"application/json\" id=\"armgym-data\">");
    html.push_str(&data);
    html.push_str("</script>\n");
    for (id, src) in [
        ("three-core", three::CORE),
        ("three-module", three::MODULE),
        ("three-orbit", three::ORBIT_CONTROLS),
    ] {
        html.push_str(&format!("<script type=\"text/plain\" id=\"{id}\">"));
        html.push_str(src);
        html.push_str("</script>\n");
    }
    html.push_str("<script type=\"module\">\n");
    html.push_str(VIEWER_JS);
    html.push_str("</script>\n</body>\n</html>\n");
    Ok(html)
}

/// Collects errors before anything else runs, into a node a headless browser's DOM dump
/// shows; the viewer adds its own failures there too.
const ERROR_COLLECTOR: &str = r#"<pre id="armgym-errors" hidden></pre>
<script>
(function () {
  var node = document.getElementById('armgym-errors');
  window.armgymErrors = [];
  function add(msg) {
    window.armgymErrors.push(String(msg));
    node.textContent = JSON.stringify(window.armgymErrors);
    node.hidden = false;
  }
  window.armgymReportError = add;
  window.addEventListener('error', function (e) {
    add((e.message || 'error') + (e.filename ? ' at ' + e.filename + ':' + e.lineno : ''));
  });
  window.addEventListener('unhandledrejection', function (e) {
    add('unhandled rejection: ' + (e.reason && (e.reason.stack || e.reason.message) || e.reason));
  });
})();
</script>
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn html_and_data_cannot_close_their_blocks() {
        assert_eq!(escape_html("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        let scene_free = Data {
            title: "</script><!--",
            frame_seconds: 0.1,
            three_version: "x",
            scene: &Scene {
                robot: crate::scene::RobotData {
                    name: "r".into(),
                    convention: "standard",
                    joints: vec![],
                    base: [0.0; 16],
                    tool: [0.0; 16],
                },
                colliders: vec![],
                task: None,
            },
            episodes: &[],
        };
        let j = data_json(&scene_free);
        assert!(!j.contains('<'));
        let back: serde_json::Value = serde_json::from_str(&j).unwrap();
        assert_eq!(back["title"], "</script><!--");
    }

    #[test]
    fn vendored_sources_hold_no_script_end_tag() {
        // A `</script` inside a text/plain block would end it early and break the page.
        for src in [three::CORE, three::MODULE, three::ORBIT_CONTROLS, VIEWER_JS] {
            assert!(!src.to_ascii_lowercase().contains("</script"));
            assert!(!src.contains("<!--"));
        }
        assert!(!three::LICENSE.contains("--"));
    }
}
