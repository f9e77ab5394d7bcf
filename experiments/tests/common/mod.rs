//! Seeded random edits of input files, shared by the parser robustness tests
//! (issue 16, item 5): SplitMix64 and one edit per call, so a failure repeats.
#![allow(dead_code)] // each test file uses what it needs

/// SplitMix64: test inputs without a dependency.
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// A number in 0..n.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const NUMBERS: [&str; 9] = [
    "nan", "inf", "-inf", "1e308", "-1e308", "0", "-1", "0.0", "1e-300",
];
const NOISE: [&str; 8] = ["\"", "[", "]", "=", "\n", "#", "x", "é"];

/// One random edit of `text`, on character boundaries.
pub fn mutate(text: &str, rng: &mut Rng) -> String {
    let chars: Vec<char> = text.chars().collect();
    let at = rng.below(chars.len());
    let mut out: String = chars[..at].iter().collect();
    let rest: String = chars[at..].iter().collect();
    match rng.below(4) {
        // Replace the number that starts at or after `at` with an extreme value.
        0 => {
            let start = rest
                .find(|c: char| c.is_ascii_digit())
                .unwrap_or(rest.len());
            let end = rest[start..]
                .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                .map_or(rest.len(), |e| start + e);
            out.push_str(&rest[..start]);
            out.push_str(NUMBERS[rng.below(NUMBERS.len())]);
            out.push_str(&rest[end..]);
        }
        // Delete a few characters.
        1 => out.extend(rest.chars().skip(1 + rng.below(8))),
        // Insert syntax noise.
        2 => {
            out.push_str(NOISE[rng.below(NOISE.len())]);
            out.push_str(&rest);
        }
        // Duplicate a line.
        _ => {
            let line_end = rest.find('\n').map_or(rest.len(), |e| e + 1);
            out.push_str(&rest[..line_end]);
            out.push_str(&rest);
        }
    }
    out
}

/// `n` random bytes (any value, so often not UTF-8), read as text the way a
/// loader reads a file: invalid sequences replaced.
pub fn random_text(rng: &mut Rng, n: usize) -> String {
    let bytes: Vec<u8> = (0..n).map(|_| (rng.next() & 0xFF) as u8).collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Panic if any CSV or JSON file under `dir` (recursively) holds a value
/// that is not a number — a CSV cell `NaN`, `inf` or `-inf`, or a JSON
/// token `NaN` / `Infinity` (issue 16, item 1: no report or table carries
/// one; "no value" is an empty cell or `null`). Returns the files scanned.
pub fn assert_no_non_finite(dir: &std::path::Path) -> usize {
    let mut scanned = 0;
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
            let text = match ext {
                "csv" | "json" => std::fs::read_to_string(&path).unwrap(),
                _ => continue,
            };
            scanned += 1;
            if ext == "csv" {
                let mut r = csv::ReaderBuilder::new()
                    .has_headers(false)
                    .flexible(true)
                    .from_reader(text.as_bytes());
                for (row, record) in r.records().enumerate() {
                    let record = record.unwrap();
                    for (col, cell) in record.iter().enumerate() {
                        let bad = matches!(
                            cell.trim(),
                            "NaN" | "nan" | "inf" | "-inf" | "Infinity" | "-Infinity"
                        );
                        assert!(
                            !bad,
                            "{}:{}: column {}: `{cell}`",
                            path.display(),
                            row + 1,
                            col + 1
                        );
                    }
                }
            } else {
                // Strict JSON has no NaN or Infinity: a file that parses holds none.
                if let Err(e) = serde_json::from_str::<serde_json::Value>(&text) {
                    panic!("{}: not strict JSON: {e}", path.display());
                }
            }
        }
    }
    scanned
}
