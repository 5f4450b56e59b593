//! The committed C header is what cbindgen generates from the sources now
//! (`AMRCOMP_BLESS=1 cargo test -p amrcomp-ffi --test header` rewrites it).

use std::path::Path;

#[test]
fn the_header_is_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cfg = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut out = Vec::new();
    cbindgen::Builder::new()
        .with_crate(dir)
        .with_config(cfg)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut out);
    let path = dir.join("include/amrcomp.h");
    if std::env::var_os("AMRCOMP_BLESS").is_some() {
        std::fs::write(&path, &out).expect("write the header");
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == out,
        "{} is stale: AMRCOMP_BLESS=1 cargo test -p amrcomp-ffi --test header rewrites it",
        path.display()
    );
}
