//! Examples a gentlegrip user copies from; see the `*.rs` files beside this one.
//! `cargo test -p gentlegrip-examples` builds every example and runs each one's test
//! (`tests/`): a custom plugin, a hardware loop, and an experiment run from code.
