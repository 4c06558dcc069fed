//! The `.rta` format, field by field: a bad value anywhere gives exactly
//! `path:line:col: expected WHAT, found "TOKEN"`, and a good file gives the scene.
//!
//! The base scene below has one of everything. Each test replaces one token and checks
//! the message, with the line and column computed here from the text.

use rta::scene::rta_file::{parse, write};
use rta::Error;

/// The base scene: `(token, what the parser calls it, its range phrase)` line by line.
/// The range phrase is what a number out of range is told it should be.
fn base() -> Vec<Vec<(&'static str, String, &'static str)>> {
    let any = "(a number)";
    let pos = "(a number greater than 0)";
    let nonneg = "(a number of at least 0)";
    let unit = "(a number from 0 to 1)";
    let v = |name: &str,
             vals: [&'static str; 3],
             range: &'static str|
     -> Vec<(&'static str, String, &'static str)> {
        ["x", "y", "z"].iter().zip(vals).map(|(a, t)| (t, format!("{name} {a}"), range)).collect()
    };
    let count = |t: &'static str, what: &str| vec![(t, format!("number of {what}"), "")];
    let cat = |parts: Vec<Vec<(&'static str, String, &'static str)>>| parts.concat();
    vec![
        v("eye position", ["0", "-8", "2"], any),
        v("view direction", ["0", "1", "-0.1"], any),
        vec![("1.5", "focal distance".into(), pos)],
        count("1", "cylinders"),
        cat(vec![
            v("cylinder position", ["-3", "4", "0"], any),
            v("cylinder colour", ["0.5", "0.5", "0.5"], unit),
            vec![("0.5", "cylinder radius".into(), pos), ("2", "cylinder surface type".into(), "")],
        ]),
        count("1", "ellipsoids"),
        cat(vec![
            v("ellipsoid position", ["2", "2", "1"], any),
            v("ellipsoid colour", ["0.2", "0.8", "0.2"], unit),
            v("ellipsoid radii", ["1", "0.5", "0.8"], pos),
            vec![
                ("3", "ellipsoid surface type".into(), ""),
                ("0.25", "ellipsoid ks".into(), unit),
                ("0.75", "ellipsoid kd".into(), unit),
            ],
        ]),
        count("2", "spheres"),
        cat(vec![
            v("sphere position", ["0", "0", "1"], any),
            v("sphere colour", ["0.9", "0.9", "1"], unit),
            vec![
                ("1", "sphere radius".into(), pos),
                ("4", "sphere surface type".into(), ""),
                ("1.5", "sphere refractive index".into(), pos),
            ],
        ]),
        cat(vec![
            v("sphere position", ["2", "-1", "0.5"], any),
            v("sphere colour", ["0.8", "0.1", "0.1"], unit),
            vec![("0.5", "sphere radius".into(), pos), ("1", "sphere surface type".into(), "")],
        ]),
        count("1", "lamps"),
        cat(vec![
            v("lamp position", ["5", "-5", "9"], any),
            v("lamp colour", ["100", "100", "90"], nonneg),
            vec![("0.2", "lamp radius".into(), nonneg)],
        ]),
        v("floor colour 1", ["1", "1", "1"], unit),
        v("floor colour 2", ["0", "0", "0.1"], unit),
        v("ambient light", ["0.2", "0.2", "0.2"], nonneg),
        v("horizon colour", ["0.8", "0.8", "0.9"], nonneg),
        v("zenith colour", ["0.1", "0.3", "0.9"], nonneg),
    ]
}

/// The text of the base scene with token number `k` replaced by `with` (or removed, and
/// everything after it, when `with` is `None`), and that token's line and column.
fn scene_with(k: usize, with: Option<&str>) -> (String, usize, usize) {
    let mut text = String::from("# a scene with one of everything\n");
    let mut n = 0;
    let mut at = (0, 0);
    for (line_no, line) in base().iter().enumerate() {
        let mut col = 1;
        let mut out = String::new();
        for (i, (tok, _, _)) in line.iter().enumerate() {
            if i > 0 {
                out.push_str("  ");
                col += 2;
            }
            if n == k {
                at = (line_no + 2, col);
                match with {
                    Some(w) => {
                        out.push_str(w);
                        col += w.chars().count();
                    }
                    None => {
                        text.push_str(&out);
                        return (text, at.0, at.1);
                    }
                }
            } else {
                out.push_str(tok);
                col += tok.chars().count();
            }
            n += 1;
        }
        text.push_str(&out);
        text.push_str("   # comment\n");
    }
    (text, at.0, at.1)
}

fn fields() -> Vec<(String, &'static str)> {
    base().into_iter().flatten().map(|(_, what, range)| (what, range)).collect()
}

fn index_of(what: &str) -> usize {
    fields().iter().position(|(w, _)| w == what).unwrap_or_else(|| panic!("no field {what}"))
}

fn message(text: &str) -> String {
    match parse("scenes/bad.rta", text) {
        Ok(_) => String::from("(parsed without error)"),
        Err(Error::Input(m)) => m,
        Err(other) => format!("(not an input error: {other})"),
    }
}

#[test]
fn the_base_scene_parses() {
    let (text, _, _) = scene_with(usize::MAX, None);
    let scene = parse("base.rta", &text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.objects.len(), 4);
    assert_eq!(scene.lamps.len(), 1);
}

#[test]
fn every_field_rejects_a_word_with_its_position() {
    for (k, (what, _)) in fields().iter().enumerate() {
        let (text, line, col) = scene_with(k, Some("abc"));
        let want = if what.starts_with("number of") {
            format!("scenes/bad.rta:{line}:{col}: expected {what} (a whole number from 0 to 10000000), found \"abc\"")
        } else if what.ends_with("surface type") {
            format!("scenes/bad.rta:{line}:{col}: expected {what} (0, 1, 2, 3 or 4), found \"abc\"")
        } else {
            format!("scenes/bad.rta:{line}:{col}: expected {what} (a number), found \"abc\"")
        };
        assert_eq!(message(&text), want, "field {k} ({what})");
    }
}

#[test]
fn every_bounded_field_rejects_a_value_out_of_range() {
    let mut checked = 0;
    for (k, (what, range)) in fields().iter().enumerate() {
        let bad = match *range {
            "(a number greater than 0)" => "0",
            "(a number of at least 0)" => "-0.5",
            "(a number from 0 to 1)" => "1.5",
            _ => continue,
        };
        let (text, line, col) = scene_with(k, Some(bad));
        // Changing ks or kd alone also breaks ks + kd = 1; the range check comes first.
        let want = format!("scenes/bad.rta:{line}:{col}: expected {what} {range}, found \"{bad}\"");
        assert_eq!(message(&text), want, "field {k} ({what})");
        checked += 1;
    }
    assert!(checked >= 30, "only {checked} bounded fields");
}

#[test]
fn every_field_reports_the_end_of_the_file_where_it_is_missing() {
    for (k, (what, _)) in fields().iter().enumerate() {
        let (text, _, _) = scene_with(k, None);
        let lines: Vec<&str> = text.split('\n').collect();
        let (line, col) = (lines.len(), lines.last().map_or(0, |l| l.chars().count()) + 1);
        let m = message(&text);
        let prefix = format!("scenes/bad.rta:{line}:{col}: expected {what} (");
        assert!(m.starts_with(&prefix) && m.ends_with("found end of file"), "field {k}: {m}");
    }
}

#[test]
fn counts_must_be_whole_numbers_within_the_limit() {
    for bad in ["-1", "2.5", "10000001", "1e3", "99999999999999999999999"] {
        let (text, line, col) = scene_with(index_of("number of cylinders"), Some(bad));
        assert_eq!(
            message(&text),
            format!("scenes/bad.rta:{line}:{col}: expected number of cylinders (a whole number from 0 to 10000000), found \"{bad}\"")
        );
    }
}

#[test]
fn an_absurd_count_is_rejected_before_anything_is_allocated() {
    // Ten million spheres are allowed by the format, but the file ends at once: the
    // parser must fail at the first missing sphere, not reserve room for all of them.
    let text = "0 0 1  0 1 0  1  0 0 10000000";
    assert_eq!(
        message(text),
        "scenes/bad.rta:1:30: expected sphere position x (a number), found end of file"
    );
}

#[test]
fn surface_types_are_zero_to_four() {
    for bad in ["5", "-1", "2.0", "x"] {
        let (text, line, col) = scene_with(index_of("cylinder surface type"), Some(bad));
        assert_eq!(message(&text), format!("scenes/bad.rta:{line}:{col}: expected cylinder surface type (0, 1, 2, 3 or 4), found \"{bad}\""));
    }
}

#[test]
fn ks_and_kd_must_sum_to_one() {
    let (text, line, col) = scene_with(index_of("ellipsoid kd"), Some("0.7"));
    assert_eq!(message(&text), format!("scenes/bad.rta:{line}:{col}: expected ellipsoid kd with ks + kd = 1 (ks is 0.25), found \"0.7\""));
}

#[test]
fn a_zero_view_direction_is_rejected_at_its_first_number() {
    let text = "0 -8 2\n  0 0 0\n1";
    assert_eq!(
        message(text),
        "scenes/bad.rta:2:3: expected view direction (a non-zero vector), found \"0 0 0\""
    );
}

#[test]
fn non_finite_numbers_are_not_numbers() {
    for bad in ["nan", "inf", "-inf", "NaN", "1e400"] {
        let (text, line, col) = scene_with(0, Some(bad));
        assert_eq!(
            message(&text),
            format!(
                "scenes/bad.rta:{line}:{col}: expected eye position x (a number), found \"{bad}\""
            )
        );
    }
}

#[test]
fn anything_after_the_zenith_colour_is_an_error() {
    let (mut text, _, _) = scene_with(usize::MAX, None);
    let line = text.matches('\n').count() + 1;
    text.push_str("  7");
    assert_eq!(
        message(&text),
        format!("scenes/bad.rta:{line}:3: expected end of file, found \"7\"")
    );
}

#[test]
fn writing_a_scene_and_reading_it_back_gives_the_same_scene() {
    for name in ["default", "sparc", "pcrt"] {
        let path = super::support::root().join(format!("scenes/{name}.rta"));
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        let scene = parse(name, &text).unwrap_or_else(|e| panic!("{e}"));
        let again = parse(name, &write(&scene)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(scene, again, "{name}");
    }
}
