//! Comparing a fresh report with its fixture in this folder, field by field.
//!
//! Set `GENTLEGRIP_BLESS_GOLDEN=1` to write the fixtures instead of comparing
//! (only when a change is meant to change the numbers; say so in the commit).

use serde_json::Value;
use std::path::{Path, PathBuf};

/// Relative tolerance of a float.
const TOLERANCE: f64 = 1e-9;

/// Keys whose values change from run to run and are not compared.
const UNCOMPARED: [&str; 1] = ["wall_s"];

/// Keys holding paths (or lists of paths): compared by file name only, since the
/// folders are temporary.
const PATH_KEYS: [&str; 4] = ["files", "file", "weights", "data"];

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

fn blessing() -> bool {
    std::env::var_os("GENTLEGRIP_BLESS_GOLDEN").is_some_and(|v| v == "1")
}

/// A fresh, empty scratch folder for one test's outputs.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gentlegrip-golden-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn file_name(v: &Value) -> Value {
    match v {
        Value::String(s) => Value::String(
            Path::new(s)
                .file_name()
                .map_or_else(|| s.clone(), |n| n.to_string_lossy().into_owned()),
        ),
        Value::Array(a) => Value::Array(a.iter().map(file_name).collect()),
        other => other.clone(),
    }
}

/// `v` without the uncompared keys and with paths cut to their file names.
fn normalised(v: &Value) -> Value {
    match v {
        Value::Object(m) => Value::Object(
            m.iter()
                .filter(|(k, _)| !UNCOMPARED.contains(&k.as_str()))
                .map(|(k, x)| {
                    let x = if PATH_KEYS.contains(&k.as_str()) {
                        file_name(x)
                    } else {
                        normalised(x)
                    };
                    (k.clone(), x)
                })
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.iter().map(normalised).collect()),
        other => other.clone(),
    }
}

fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= TOLERANCE * a.abs().max(b.abs())
}

/// The first key path where `actual` differs from `expected`, with both values.
fn first_difference(path: &str, expected: &Value, actual: &Value) -> Option<String> {
    let differs = || Some(format!("{path}: expected {expected}, got {actual}"));
    match (expected, actual) {
        (Value::Number(e), Value::Number(a)) => match (e.as_u64(), a.as_u64()) {
            (Some(e), Some(a)) => (e != a).then(differs).flatten(),
            _ => match (e.as_f64(), a.as_f64()) {
                (Some(e), Some(a)) if close(e, a) => None,
                _ => differs(),
            },
        },
        (Value::Array(e), Value::Array(a)) => {
            if e.len() != a.len() {
                return Some(format!(
                    "{path}: expected {} element(s), got {}",
                    e.len(),
                    a.len()
                ));
            }
            e.iter()
                .zip(a)
                .enumerate()
                .find_map(|(i, (e, a))| first_difference(&format!("{path}[{i}]"), e, a))
        }
        (Value::Object(e), Value::Object(a)) => {
            if let Some(k) = e.keys().find(|k| !a.contains_key(*k)) {
                return Some(format!("{path}.{k}: missing"));
            }
            if let Some(k) = a.keys().find(|k| !e.contains_key(*k)) {
                return Some(format!("{path}.{k}: not in the fixture"));
            }
            e.iter()
                .find_map(|(k, x)| first_difference(&format!("{path}.{k}"), x, &a[k]))
        }
        _ => (expected != actual).then(differs).flatten(),
    }
}

/// Compare `report` with the fixture `name.json` (or write it when blessing).
pub fn check_json(name: &str, report: &Value) {
    let path = fixture(&format!("{name}.json"));
    let actual = normalised(report);
    if blessing() {
        let text = serde_json::to_string_pretty(&actual).unwrap();
        std::fs::write(&path, text + "\n").unwrap();
        return;
    }
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (bless the fixtures?)", path.display()));
    let expected: Value = serde_json::from_str(&text).unwrap();
    if let Some(d) = first_difference(name, &expected, &actual) {
        panic!("{name}: the report differs from {}: {d}", path.display());
    }
}

/// Whether two CSV cells agree: the same text, or two numbers that differ within
/// the tolerance. The same number written differently (`1` and `1.0`) is a
/// change of format and fails.
fn cells_agree(e: &str, a: &str) -> bool {
    if e == a {
        return true;
    }
    match (e.parse::<f64>(), a.parse::<f64>()) {
        (Ok(x), Ok(y)) => x != y && close(x, y),
        _ => false,
    }
}

/// Compare the CSV file `file` with the fixture `name.csv` (or write it when blessing).
pub fn check_csv(name: &str, file: &Path) {
    let path = fixture(&format!("{name}.csv"));
    let actual = std::fs::read_to_string(file).unwrap();
    if blessing() {
        std::fs::write(&path, &actual).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (bless the fixtures?)", path.display()));
    let records = |text: &str| -> Vec<Vec<String>> {
        csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(text.as_bytes())
            .records()
            .map(|r| r.unwrap().iter().map(str::to_string).collect())
            .collect()
    };
    let (e, a) = (records(&expected), records(&actual));
    assert_eq!(e.len(), a.len(), "{name}: rows (header included)");
    let header = &e[0];
    for (row, (er, ar)) in e.iter().zip(&a).enumerate() {
        assert_eq!(er.len(), ar.len(), "{name}: row {row}: columns");
        for (col, (ec, ac)) in er.iter().zip(ar).enumerate() {
            assert!(
                cells_agree(ec, ac),
                "{name}: row {row}, column `{}`: expected {ec:?}, got {ac:?}",
                header[col]
            );
        }
    }
}

/// A synthetic BTS3 file: half of the thumb's electrodes drop on the grasps that slip.
pub fn synthetic_bts3(path: &Path) {
    std::fs::write(path, gentlegrip_datasets::bts3::synthetic_text()).unwrap();
}

#[test]
fn differences_are_found_and_named() {
    let e: Value =
        serde_json::json!({"a": [1.0, {"b": 2.0}], "wall_s": 1.0, "files": ["/x/y.csv"]});
    let same: Value =
        serde_json::json!({"a": [1.0, {"b": 2.0 + 1e-12}], "wall_s": 9.0, "files": ["/z/y.csv"]});
    assert_eq!(
        first_difference("r", &normalised(&e), &normalised(&same)),
        None
    );
    let other: Value = serde_json::json!({"a": [1.0, {"b": 2.1}], "files": ["/x/y.csv"]});
    assert_eq!(
        first_difference("r", &normalised(&e), &normalised(&other)).unwrap(),
        "r.a[1].b: expected 2.0, got 2.1"
    );
    assert!(cells_agree("0.5", "0.5"));
    assert!(cells_agree("0.1", "0.10000000000000002"));
    assert!(!cells_agree("1", "1.0"), "a change of format");
    assert!(!cells_agree("NaN", "nan"));
}
