//! Printing an error chain with each message once.

/// The error and its causes joined by `: `, leaving out each cause that the
/// message before it ends with (a cause it printed as its own tail).
///
/// Many errors print their source inside their own message and also return it
/// as [`std::error::Error::source`] (a located pipeline error wraps a build error
/// that wraps a stage error); printing the whole chain, as `{:#}` does, would then
/// repeat one message two to four times. Only the tail counts: a cause whose text
/// merely occurs inside the message before it (`disk` inside `disk full: …`) is
/// new information and is printed.
pub fn error_text(e: &anyhow::Error) -> String {
    let mut text = String::new();
    let mut previous = String::new();
    for cause in e.chain() {
        let message = cause.to_string();
        let repeat = !previous.is_empty() && previous.ends_with(&message);
        if !repeat {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&message);
        }
        previous = message;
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

    #[test]
    fn a_cause_found_only_inside_the_message_before_it_is_printed() {
        // `disk gone` occurs in the context, but not as its tail: it is the cause.
        let inner = std::io::Error::other("disk gone");
        let e = anyhow::Error::new(inner).context("the disk gone quiet is /dev/sdb");
        assert_eq!(error_text(&e), "the disk gone quiet is /dev/sdb: disk gone");
    }
}
