//! The committed Rust bindings (src/ffi/bindings.rs) must be what bindgen makes of cpp/mcdem.h.
//!
//! Regenerate after changing the header with
//! `MCDEM_BLESS=1 cargo test --test bindings` (needs libclang, Debian package libclang-dev).

use std::path::Path;

fn generate() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let header = root.join("cpp/mcdem.h");
    let text = bindgen::Builder::default()
        .header(header.to_str().expect("utf-8 path"))
        .allowlist_type("mcdem_.*")
        .allowlist_var("MCDEM_.*")
        .default_enum_style(bindgen::EnumVariation::ModuleConsts)
        .layout_tests(true)
        .generate_comments(true)
        .generate()
        .expect("bindgen failed on cpp/mcdem.h")
        .to_string();
    format!("// Generated from cpp/mcdem.h by bindgen; do not edit.\n// Regenerate: MCDEM_BLESS=1 cargo test --test bindings\n\n{text}")
}

#[test]
fn committed_bindings_match_the_header() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/ffi/bindings.rs");
    let fresh = generate();
    if std::env::var_os("MCDEM_BLESS").is_some() {
        std::fs::write(&path, &fresh).expect("write bindings");
        return;
    }
    let committed = std::fs::read_to_string(&path).expect("read src/ffi/bindings.rs");
    assert!(
        committed == fresh,
        "src/ffi/bindings.rs is out of date with cpp/mcdem.h; regenerate with \
         `MCDEM_BLESS=1 cargo test --test bindings`"
    );
}
