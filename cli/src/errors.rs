//! Printing an error chain with each message once.

/// The error and its causes joined by `: `, leaving out every cause whose text
/// the message so far already holds.
///
/// Many errors print their source inside their own message and also return it
/// as [`std::error::Error::source`] (a located pipeline error wraps a build error
/// that wraps a stage error); printing the whole chain, as `{:#}` does, would then
/// repeat one message two to four times.
pub fn error_text(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let message = cause.to_string();
        if text.contains(&message) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&message);
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An error that prints its source and also returns it, as many do.
    #[derive(Debug)]
    struct Outer(std::io::Error);

    impl std::fmt::Display for Outer {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "outer: {}", self.0)
        }
    }

    impl std::error::Error for Outer {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }

    #[test]
    fn a_source_printed_inside_its_error_appears_once() {
        let inner = std::io::Error::other("disk gone");
        let e = anyhow::Error::new(Outer(inner)).context("saving");
        assert_eq!(format!("{e:#}"), "saving: outer: disk gone: disk gone");
        assert_eq!(error_text(&e), "saving: outer: disk gone");
    }
}
