//! Examples a gentlegrip user copies from; see the `*.rs` files beside this one.
//! `cargo test -p gentlegrip-examples` builds every example and runs the custom-plugin one.
