//! A robot as robot-file text (`robots/*.toml`, the schema of [`crate::parse_robot`]).

use crate::{rpy_from_rotation, Convention, JointKind, Pose, PrismaticAxis, Robot};
use std::fmt::Write;

/// A number as TOML: the shortest text that reads back as the same `f64` (Rust's `{:?}`,
/// always with a `.` or an exponent, so TOML reads a float).
fn num(v: f64) -> String {
    // −0 (from rounding) reads as 0 and looks like a sign error.
    let v = if v == 0.0 { 0.0 } else { v };
    format!("{v:?}")
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|&x| num(x)).collect();
    format!("[{}]", items.join(", "))
}

/// TOML basic string with `"`, `\` and control characters escaped.
fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn frame(out: &mut String, key: &str, p: &Pose) {
    let t = p.translation.vector;
    let _ = writeln!(out, "\n[{key}]");
    let _ = writeln!(out, "translation = {}", list(&[t.x, t.y, t.z]));
    let _ = writeln!(out, "rpy = {}", list(&rpy_from_rotation(&p.rotation)));
}

/// Robot-file text for `robot`: `name`, `source` (as given), `convention`, one `[[joints]]`
/// table per joint (preceded by `# ` + `joint_notes[i]` where given), `[base]` and `[tool]`
/// unless identity, and `[homes]`. Numbers are written so that they read back bit for bit;
/// base and tool as roll–pitch–yaw, which reads back to rounding (about 1e-16).
///
/// [`crate::parse_robot`] of the text gives the same robot.
pub fn robot_file_text(robot: &Robot, source: &str, joint_notes: &[String]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "name = {}", quoted(robot.name()));
    if source.contains('\n')
        && !source.contains("'''")
        && !source
            .chars()
            .any(|c| c.is_control() && c != '\n' && c != '\t')
    {
        // A literal multi-line string keeps a long provenance note readable.
        let _ = writeln!(out, "source = '''\n{}\n'''", source.trim_end());
    } else {
        let _ = writeln!(out, "source = {}", quoted(source));
    }
    let convention = match robot.convention() {
        Convention::Standard => "standard",
        Convention::Modified => "modified",
    };
    let _ = writeln!(out, "convention = \"{convention}\"");
    for (i, j) in robot.joints().iter().enumerate() {
        out.push('\n');
        if let Some(note) = joint_notes.get(i) {
            for line in note.lines() {
                let _ = writeln!(out, "# {line}");
            }
        }
        out.push_str("[[joints]]\n");
        let kind = match j.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        let _ = writeln!(out, "kind = \"{kind}\"");
        for (key, v) in [
            ("theta", j.theta),
            ("a", j.a),
            ("d", j.d),
            ("alpha", j.alpha),
        ] {
            let _ = writeln!(out, "{key} = {}", num(v));
        }
        let _ = writeln!(out, "limits = {}", list(&j.limits));
        if j.direction != 1.0 {
            let _ = writeln!(out, "direction = -1");
        }
        if j.kind == JointKind::Prismatic && j.axis == PrismaticAxis::X {
            out.push_str("axis = \"x\"\n");
        }
    }
    if *robot.base() != Pose::identity() {
        frame(&mut out, "base", robot.base());
    }
    if *robot.tool() != Pose::identity() {
        frame(&mut out, "tool", robot.tool());
    }
    if !robot.homes().is_empty() {
        out.push_str("\n[homes]\n");
        for (name, q) in robot.homes() {
            let _ = writeln!(out, "{} = {}", quoted(name), list(q));
        }
    }
    out
}
